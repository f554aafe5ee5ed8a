"""What each row reports about a mesh, all against the closed forms.

interpolation_error: P1 interpolant of u against u, each triangle split into 4 x 4 = 16
sub-triangles with the 7-point degree-5 (Dunavant) rule on each (112 points per triangle);
L-inf is the max over those points and the sub-triangles' vertices.
edge_lengths: l_M(e) = integral over the edge of sqrt(e^T M(x) e), 8-point Gauss-Legendre.
obtuse_percent: % of all triangle angles above 120 degrees.
"""

import numpy as np

from domains import unique_edges

_CHUNK = 8000  # triangles per block of the error quadrature

# Dunavant degree 5: (weight, barycentric a, b, b) orbits.
_A1, _B1 = 0.059715871789770, 0.470142064105115
_A2, _B2 = 0.797426985353087, 0.101286507323456
_W1, _W2 = 0.132394152788506, 0.125939180544827
_DUNAVANT5 = np.array(
    [(1 / 3, 1 / 3, 1 / 3)] + [(_A1, _B1, _B1), (_B1, _A1, _B1), (_B1, _B1, _A1)]
    + [(_A2, _B2, _B2), (_B2, _A2, _B2), (_B2, _B2, _A2)])
_DUNAVANT5_W = np.array([0.225] + [_W1] * 3 + [_W2] * 3)


def _reference_rule(s=4):
    """Barycentric points and weights (summing to 1) of the composite rule on s^2 sub-triangles,
    and the barycentric lattice of their vertices (for L-inf)."""
    subs = []
    for i in range(s):
        for j in range(s - i):
            subs.append([(i, j), (i + 1, j), (i, j + 1)])
            if i + j < s - 1:
                subs.append([(i + 1, j), (i + 1, j + 1), (i, j + 1)])
    subs = np.array(subs, float) / s                      # (s^2, 3 corners, (a, b))
    ab = np.einsum("qk,tkd->tqd", _DUNAVANT5, subs).reshape(-1, 2)
    pts = np.column_stack([1 - ab.sum(1), ab])
    w = np.tile(_DUNAVANT5_W, len(subs)) / len(subs)
    lat = np.array([(i, j) for i in range(s + 1) for j in range(s + 1 - i)], float) / s
    lattice = np.column_stack([1 - lat.sum(1), lat])
    return np.concatenate([pts, lattice]), np.concatenate([w, np.zeros(len(lattice))])


_RULE_P, _RULE_W = _reference_rule()


def interpolation_error(mesh, u):
    """(L2, L-inf) of u - I_h u, I_h the P1 interpolant at the mesh's vertices."""
    xy, tri = mesh["xy"], mesh["tri"]
    uv = u(xy[:, 0], xy[:, 1])
    l2sq, linf = 0.0, 0.0
    for s in range(0, len(tri), _CHUNK):
        t = tri[s:s + _CHUNK]
        p = xy[t]                                                     # (m, 3, 2)
        x = np.einsum("qk,mkd->mqd", _RULE_P, p)
        uh = np.einsum("qk,mk->mq", _RULE_P, uv[t])
        e = u(x[..., 0], x[..., 1]) - uh
        e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        l2sq += float(area @ ((e * e) @ _RULE_W))
        linf = max(linf, float(np.abs(e).max()))
    return np.sqrt(l2sq), linf


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_X, _GL_W = 0.5 * (_GL_X + 1), 0.5 * _GL_W


def edge_lengths(mesh, metric_at):
    """Metric length of every edge in metric_at (xy (n, 2) -> (n, 3) m11 m12 m22)."""
    xy = mesh["xy"]
    e = unique_edges(mesh["tri"])
    a, d = xy[e[:, 0]], xy[e[:, 1]] - xy[e[:, 0]]
    pts = (a[:, None, :] + _GL_X[None, :, None] * d[:, None, :]).reshape(-1, 2)
    m = metric_at(pts).reshape(len(e), len(_GL_X), 3)
    dx, dy = d[:, None, 0], d[:, None, 1]
    q = m[..., 0] * dx * dx + 2 * m[..., 1] * dx * dy + m[..., 2] * dy * dy
    return np.sqrt(np.maximum(q, 0)) @ _GL_W


def obtuse_percent(mesh, limit_deg=120.0):
    """% of the triangles' angles above limit_deg."""
    p = mesh["xy"][mesh["tri"]]
    cosines = []
    for k in range(3):
        u, v = p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]
        cosines.append((u * v).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)))
    return 100.0 * float(np.mean(np.concatenate(cosines) < np.cos(np.radians(limit_deg))))


def area_defect(mesh, domain):
    """|area of the triangles - area of the domain| / area of the domain."""
    p = mesh["xy"][mesh["tri"]]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    a = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    return abs(a - domain.area) / domain.area
