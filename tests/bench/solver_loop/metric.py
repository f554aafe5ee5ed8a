"""The fixed continuous metric of a case: the Lp Hessian metric of its exact Hessian.

    B(x) = det(|H|)^(-1/(2p+2)) |H|      (p = inf: B = |H|),  |H| = R |Lambda| R^T
    M(x) = clip(c B(x))

|lambda| is floored at 1e-10 and the anisotropy of |H| capped before the Lp factor (so that a
one-directional Hessian, the wall layer's, keeps a finite factor); then the eigenvalues of c B
are clipped to [1 / hmax^2, 1 / hmin^2] and the anisotropy capped again (h_max / h_min <= amax).
c is fixed once per (case, N) so that the complexity AFTER clipping, the integral of
sqrt(det M) over the domain, is N: bisection on log c with a centroid rule on the coarse mesh
subdivided into 1.5M-2.1M sub-triangles (spacing ~1e-3 on the unit square: the 0.005-wide
shock is integrated honestly). Every loop call evaluates M exactly at the current mesh's vertices.
"""

import numpy as np

CHUNK = 400_000


def eig_sym(a, b, c):
    """Eigen-decomposition of [[a, b], [b, c]]: (l1 >= l2, cos t, sin t), (cos t, sin t) the
    eigenvector of l1."""
    m, d = 0.5 * (a + c), np.hypot(0.5 * (a - c), b)
    t = 0.5 * np.arctan2(2 * b, a - c)
    return m + d, m - d, np.cos(t), np.sin(t)


def compose(l1, l2, ct, st):
    """(m11, m12, m22) of R diag(l1, l2) R^T, R = [[ct, -st], [st, ct]], as an (n, 3) array."""
    return np.column_stack([l1 * ct * ct + l2 * st * st, (l1 - l2) * ct * st,
                            l1 * st * st + l2 * ct * ct])


def sub_centroids(mesh, points_wanted=4_000_000):
    """Centroids and areas of a uniform subdivision of each triangle of `mesh` into s^2
    sub-triangles, s the largest power of two that gives at most `points_wanted` in all."""
    s = 1
    while len(mesh["tri"]) * (2 * s) ** 2 <= points_wanted:
        s *= 2
    bary = []
    for i in range(s):
        for j in range(s - i):
            bary.append(((i + 1 / 3) / s, (j + 1 / 3) / s))        # upward sub-triangle
            if i + j < s - 1:
                bary.append(((i + 2 / 3) / s, (j + 2 / 3) / s))    # downward one
    ab = np.array(bary)
    lam = np.column_stack([1 - ab.sum(1), ab])
    p = mesh["xy"][mesh["tri"]]                       # (m, 3, 2)
    pts = np.einsum("qk,mkd->mqd", lam, p).reshape(-1, 2)
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    w = np.repeat(area / len(ab), len(ab))
    return pts, w


class ExactMetric:
    """M(x) of `case` for the target complexity `n_target` (see the module docstring)."""

    def __init__(self, case, n_target, p=2.0, amax=1e3, quad=None):
        self.case, self.n_target, self.p, self.amax = case, n_target, p, amax
        self.lmin, self.lmax = 1.0 / case.hmax ** 2, 1.0 / case.hmin ** 2
        if quad is None:
            quad = sub_centroids(case.domain.coarse_mesh())
        pts, self.quad_w = quad
        self.quad = quad
        self.base_l = np.concatenate([self._base(pts[i:i + CHUNK])[0]
                                      for i in range(0, len(pts), CHUNK)], axis=1)
        self.c = self._solve_c()
        self.complexity = self.integral(self.c)

    def _base(self, pts):
        """(l1, l2, cos t, sin t) of B at the points."""
        l1, l2, ct, st = eig_sym(*self.case.hessian(pts[:, 0], pts[:, 1]))
        a1, a2 = np.abs(l1), np.abs(l2)
        big = np.maximum(np.maximum(a1, a2), 1e-10)
        small = np.maximum(np.minimum(a1, a2), big / self.amax ** 2)
        # Keep the eigenvector of the larger |lambda| first.
        swap = a2 > a1
        ct, st = np.where(swap, -st, ct), np.where(swap, ct, st)
        if np.isfinite(self.p):
            f = (big * small) ** (-1.0 / (2 * self.p + 2))
            big, small = f * big, f * small
        return np.stack([big, small]), ct, st

    def _clip(self, big, small, c):
        big = np.clip(c * big, self.lmin, self.lmax)
        small = np.clip(c * small, np.maximum(self.lmin, big / self.amax ** 2), self.lmax)
        return big, small

    def integral(self, c):
        """The complexity of clip(c B) by the quadrature."""
        big, small = self._clip(self.base_l[0], self.base_l[1], c)
        return float(np.sum(self.quad_w * np.sqrt(big * small)))

    def _solve_c(self):
        lo, hi = 1e-12, 1e12
        for _ in range(100):
            mid = np.sqrt(lo * hi)
            if self.integral(mid) < self.n_target:
                lo = mid
            else:
                hi = mid
            if hi / lo < 1 + 1e-6:
                break
        return np.sqrt(lo * hi)

    def scaled(self, n_target):
        """The same case's metric for another complexity (the quadrature is reused)."""
        return ExactMetric(self.case, n_target, self.p, self.amax, self.quad)

    def at(self, xy):
        """(m11, m12, m22) at the points xy (n, 2), as an (n, 3) array."""
        out = []
        for i in range(0, len(xy), CHUNK):
            (big, small), ct, st = self._base(xy[i:i + CHUNK])
            big, small = self._clip(big, small, self.c)
            out.append(compose(big, small, ct, st))
        return np.concatenate(out) if out else np.zeros((0, 3))
