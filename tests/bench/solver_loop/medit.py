"""Medit ASCII files as the three tools read and write them.

A mesh here is a plain dict of numpy arrays:
    xy (n, 2) float, tri (m, 3) int (0-based, counter-clockwise),
    edge (k, 2) int (boundary edges), edge_ref (k,) int, corners (c,) int.
Only what the tools need is written: Vertices, Edges (with refs), Triangles, Corners
(and RequiredVertices = the corners, so that no tool moves or drops them).
"""

import re

import numpy as np

_KEYWORDS = {"vertices", "triangles", "edges", "corners", "dimension", "end"}


def _tokens(path):
    """The file's whitespace-separated tokens, without comments and quoted strings."""
    with open(path) as f:
        text = f.read()
    text = re.sub(r'"[^"]*"', " ", text)
    text = re.sub(r"#[^\n]*", " ", text)
    return text.split()


def read_mesh(path):
    """Vertices, Triangles, Edges (+ refs) and Corners of a Medit .mesh (2D, or planar 3D).

    Unknown sections (BAMG's and mmg's extras) are skipped: a section runs until the next token
    that starts with a letter.
    """
    tok = _tokens(path)
    dim, i = 2, 0
    out = {"xy": np.zeros((0, 2)), "tri": np.zeros((0, 3), int),
           "edge": np.zeros((0, 2), int), "edge_ref": np.zeros(0, int),
           "corners": np.zeros(0, int)}
    while i < len(tok):
        kw = tok[i].lower()
        i += 1
        if kw == "dimension":
            dim = int(tok[i])
            i += 1
        elif kw in ("vertices", "triangles", "edges", "corners"):
            n = int(tok[i])
            i += 1
            width = {"vertices": dim + 1, "triangles": 4, "edges": 3, "corners": 1}[kw]
            block = np.array(tok[i:i + n * width], dtype=float).reshape(n, width)
            i += n * width
            if kw == "vertices":
                out["xy"] = block[:, :2].copy()
            elif kw == "triangles":
                out["tri"] = block[:, :3].astype(int) - 1
            elif kw == "edges":
                out["edge"] = block[:, :2].astype(int) - 1
                out["edge_ref"] = block[:, 2].astype(int)
            else:
                out["corners"] = block[:, 0].astype(int) - 1
        elif kw == "end":
            break
        else:  # unknown section (or its count/values): skip to the next keyword
            while i < len(tok) and not tok[i][0].isalpha():
                i += 1
    return out


def write_mesh(path, mesh):
    """Writes `mesh` (see the module docstring) as Medit ASCII, version 2."""
    xy, tri, edge = mesh["xy"], mesh["tri"], mesh["edge"]
    corners = mesh["corners"]
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\n\nDimension 2\n\n")
        f.write(f"Vertices\n{len(xy)}\n")
        np.savetxt(f, np.column_stack([xy, np.ones(len(xy))]), fmt="%.17g %.17g %d")
        f.write(f"\nEdges\n{len(edge)}\n")
        np.savetxt(f, np.column_stack([edge + 1, mesh["edge_ref"]]), fmt="%d")
        f.write(f"\nTriangles\n{len(tri)}\n")
        np.savetxt(f, np.column_stack([tri + 1, np.ones(len(tri), int)]), fmt="%d")
        for section in ("Corners", "RequiredVertices"):
            f.write(f"\n{section}\n{len(corners)}\n")
            np.savetxt(f, corners[:, None] + 1, fmt="%d")
        f.write("\nEnd\n")


def write_sol(path, values, kind):
    """A Medit .sol at the vertices: kind 1 = scalar (values (n,)), 3 = metric (n, 3) as
    m11 m12 m22 (the 2D order of amesh, mmg and Medit)."""
    values = np.asarray(values, float).reshape(len(values), -1)
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\n\nDimension 2\n\n")
        f.write(f"SolAtVertices\n{len(values)}\n1 {kind}\n")
        np.savetxt(f, values, fmt="%.17g")
        f.write("\nEnd\n")


def write_mtr(path, metric):
    """BAMG's metric file: "nv 3", then m11 m12 m22 per vertex."""
    with open(path, "w") as f:
        f.write(f"{len(metric)} 3\n")
        np.savetxt(f, metric, fmt="%.17g")
