"""Polygonal domains: their coarse starting meshes, and the boundary of any mesh of them.

Every tool's output is rebuilt into the same clean form before the next call (boundary edges
from the triangles, refs from the polygon side they lie on, corners = the polygon's vertices),
so that the three tools are always fed equivalent inputs whatever extras their writers add.
"""

import numpy as np


class Domain:
    """A polygon (counter-clockwise corners; side i, from corner i to i+1, has ref i+1) and the
    quadrilateral patches (4 corners each, counter-clockwise) that tile it for the coarse mesh."""

    def __init__(self, polygon, patches):
        self.polygon = np.asarray(polygon, float)
        self.patches = [np.asarray(p, float) for p in patches]

    @property
    def area(self):
        """The polygon's area (shoelace)."""
        x, y = self.polygon.T
        return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))

    @property
    def diameter(self):
        """Largest distance between two corners."""
        d = self.polygon[:, None, :] - self.polygon[None, :, :]
        return float(np.sqrt((d ** 2).sum(-1)).max())

    def coarse_mesh(self, n=8):
        """An n x n grid of each patch (bilinear map, each cell split in two), patches merged."""
        s = np.linspace(0.0, 1.0, n + 1)
        a, b = np.meshgrid(s, s, indexing="ij")
        a, b = a.ravel(), b.ravel()
        pts, tris = [], []
        idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        v00, v10 = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        v11, v01 = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        local = np.concatenate([np.column_stack([v00, v10, v11]),
                                np.column_stack([v00, v11, v01])])
        for k, p in enumerate(self.patches):
            w = np.column_stack([(1 - a) * (1 - b), a * (1 - b), a * b, (1 - a) * b])
            pts.append(w @ p)
            tris.append(local + k * (n + 1) ** 2)
        xy, tri = np.concatenate(pts), np.concatenate(tris)
        # Merge the patches' shared vertices.
        key = np.round(xy / (1e-9 * self.diameter)).astype(np.int64)
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        return self.finish({"xy": xy[first], "tri": inverse.ravel()[tri]})

    def finish(self, mesh):
        """The clean mesh of `mesh`'s triangles: unused vertices dropped, triangles made
        counter-clockwise, boundary edges with the ref of their polygon side, corners found.
        mesh["lost_corners"] counts polygon corners with no vertex on them."""
        xy, tri = np.asarray(mesh["xy"], float), np.asarray(mesh["tri"], int)
        used = np.unique(tri)
        renum = np.full(len(xy), -1)
        renum[used] = np.arange(len(used))
        xy, tri = xy[used], renum[tri]
        p0, p1, p2 = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
        e1, e2 = p1 - p0, p2 - p0
        det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        tri = tri.copy()
        flip = det < 0
        tri[flip] = tri[flip][:, [0, 2, 1]]
        edge = boundary_edges(tri)
        tol = 1e-7 * self.diameter
        ref = self.side_of(0.5 * (xy[edge[:, 0]] + xy[edge[:, 1]]), tol)
        d = np.sqrt(((xy[None, :, :] - self.polygon[:, None, :]) ** 2).sum(-1))
        near = d.argmin(1)
        found = d[np.arange(len(self.polygon)), near] < tol
        return {"xy": xy, "tri": tri, "edge": edge, "edge_ref": ref,
                "corners": near[found], "lost_corners": int((~found).sum())}

    def side_of(self, pts, tol):
        """The ref (1-based polygon side) of each point, 0 when on no side."""
        a = self.polygon
        b = np.roll(a, -1, axis=0)
        ab = b - a
        t = np.einsum("nsk,sk->ns", pts[:, None, :] - a[None], ab) / (ab ** 2).sum(1)
        t = np.clip(t, 0, 1)
        foot = a[None] + t[..., None] * ab[None]
        dist = np.sqrt(((pts[:, None, :] - foot) ** 2).sum(-1))
        side = dist.argmin(1)
        return np.where(dist[np.arange(len(pts)), side] < tol, side + 1, 0)


def boundary_edges(tri):
    """Edges (oriented as in their triangle) that belong to exactly one triangle."""
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    key = np.sort(e, axis=1)
    _, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return e[count[inv.ravel()] == 1]


def unique_edges(tri):
    """Every edge of the triangles once (sorted vertex pairs)."""
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    return np.unique(np.sort(e, axis=1), axis=0)


def square(x0, y0, x1, y1):
    """The rectangle [x0, x1] x [y0, y1] as one patch."""
    c = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return Domain(c, [c])


def l_shape():
    """[-1, 1]^2 minus [0, 1] x [-1, 0]; the re-entrant corner is the origin."""
    poly = [(-1, -1), (0, -1), (0, 0), (1, 0), (1, 1), (-1, 1)]
    patches = [[(-1, -1), (0, -1), (0, 0), (-1, 0)],
               [(-1, 0), (0, 0), (0, 1), (-1, 1)],
               [(0, 0), (1, 0), (1, 1), (0, 1)]]
    return Domain(poly, patches)


def trapezoid(angle_deg):
    """Bottom wall [0, 1] x {0}, right wall x = 1, top y = 1, and a left wall that meets the
    bottom one at `angle_deg` (interior angle)."""
    x = 1.0 / np.tan(np.radians(angle_deg))
    c = [(0, 0), (1, 0), (1, 1), (x, 1)]
    return Domain(c, [c])
