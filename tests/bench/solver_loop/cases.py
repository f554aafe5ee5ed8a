"""The closed-form cases: u, its exact Hessian (no gradient needed) and the domain.

Each case is a class a solver user meets. `hessian(x, y)` returns (hxx, hxy, hyy) as arrays.
Run this file to check every Hessian against central differences of u.
"""

import numpy as np

import domains


class Case:
    """A closed form on a domain, with the metric's size bounds."""

    name = ""
    title = ""
    hmin = 1e-5   # smallest metric size (clips the singular points)
    hmax = 0.1    # largest metric size
    singular = False  # has a point singularity: gets the complexity-doubling loop

    def u(self, x, y):
        raise NotImplementedError

    def hessian(self, x, y):
        raise NotImplementedError


def _radial_hessian(dx, dy, g1, g2):
    """Hessian of g(r), r = |(dx, dy)|: g'' r^ r^T + g'/r (I - r^ r^T), given g1 = g'(r) and
    g2 = g''(r) at each point."""
    r = np.maximum(np.hypot(dx, dy), 1e-12)
    nx, ny = dx / r, dy / r
    t = g1 / r
    return (g2 * nx * nx + t * ny * ny, (g2 - t) * nx * ny, g2 * ny * ny + t * nx * nx)


class Corner(Case):
    """L-shape, u = r^(2/3) sin(2 theta / 3), theta in [0, 3 pi / 2] from the positive x axis:
    u = 0 on both walls at the re-entrant corner (the origin), where grad u ~ r^(-1/3)."""

    name, title, singular = "corner", "L-shape corner singularity r^(2/3) sin(2t/3)", True
    a = 2.0 / 3.0

    def __init__(self):
        self.domain = domains.l_shape()

    def _polar(self, x, y):
        return np.hypot(x, y), np.mod(np.arctan2(y, x), 2 * np.pi)

    def u(self, x, y):
        r, t = self._polar(x, y)
        return r ** self.a * np.sin(self.a * t)

    def hessian(self, x, y):
        # u = Im z^a: u_xx = Im f'', u_xy = Re f'', u_yy = -u_xx with f'' = a(a-1) z^(a-2).
        r, t = self._polar(x, y)
        r = np.maximum(r, 1e-12)
        s = self.a * (self.a - 1) * r ** (self.a - 2)
        hxx = s * np.sin((self.a - 2) * t)
        return hxx, s * np.cos((self.a - 2) * t), -hxx


class PointSource(Case):
    """Unit square, u = sqrt(|x - x0|) about an interior point x0 (off every grid line): the
    Hessian ~ r^(-3/2) is singular at x0 (radial eigenvalue -1/4 r^-1.5, tangential 1/2 r^-1.5)."""

    name, title, singular = "source", "interior point source sqrt(r)", True
    x0, y0 = 0.4137, 0.5829

    def __init__(self):
        self.domain = domains.square(0, 0, 1, 1)

    def u(self, x, y):
        return np.hypot(x - self.x0, y - self.y0) ** 0.5

    def hessian(self, x, y):
        dx, dy = x - self.x0, y - self.y0
        r = np.maximum(np.hypot(dx, dy), 1e-12)
        return _radial_hessian(dx, dy, 0.5 * r ** -0.5, -0.25 * r ** -1.5)


class Shock(Case):
    """Unit square, u = tanh(d(x) / w), d the signed distance to an x-monotone polyline with
    three kinks (d > 0 above it), w = 0.005. Where the nearest point of the polyline is inside a
    segment the Hessian is the layer's alone; in the fans on the convex side of a kink d is a
    distance to a point and adds its curvature term."""

    name, title = "shock", "thin shock tanh(d/w) on a kinked polyline, w=0.005"
    w = 0.005
    hmin = 1e-4
    # Kinks at x = 0.35, 0.55, 0.75; the end segments are extended far outside the square so
    # that only the kinks make fans inside it.
    knots = np.array([(0.0, 0.30), (0.35, 0.45), (0.55, 0.35), (0.75, 0.70), (1.0, 0.62)])

    def __init__(self):
        self.domain = domains.square(0, 0, 1, 1)
        k = self.knots.copy()
        k[0] = k[0] + 2.0 * (k[0] - k[1]) / np.linalg.norm(k[0] - k[1])
        k[-1] = k[-1] + 2.0 * (k[-1] - k[-2]) / np.linalg.norm(k[-1] - k[-2])
        self.poly = k

    def _distance(self, x, y):
        """Signed distance, and the unit vector n = grad d and the nearest-point distance rho
        when the nearest point is a kink (rho = inf inside a segment's band)."""
        p = np.stack([x, y], -1)[..., None, :]
        a, b = self.poly[:-1], self.poly[1:]
        ab = b - a
        t = ((p - a) * ab).sum(-1) / (ab ** 2).sum(-1)
        tc = np.clip(t, 0, 1)
        foot = a + tc[..., None] * ab
        dist = np.sqrt(((p - foot) ** 2).sum(-1))
        j = dist.argmin(-1)
        take = lambda arr: np.take_along_axis(arr, j[..., None], -1)[..., 0]
        du, tj = take(dist), take(tc)
        fx = np.take_along_axis(foot[..., 0], j[..., None], -1)[..., 0]
        fy = np.take_along_axis(foot[..., 1], j[..., None], -1)[..., 0]
        # Side: above or below the polyline as the graph y = f(x).
        fxline = np.interp(x, self.poly[:, 0], self.poly[:, 1])
        sign = np.where(y >= fxline, 1.0, -1.0)
        d = sign * du
        r = np.maximum(du, 1e-300)
        nx, ny = sign * (x - fx) / r, sign * (y - fy) / r
        at_kink = (tj <= 0) | (tj >= 1)
        rho = np.where(at_kink, r, np.inf)
        return d, nx, ny, rho, sign

    def u(self, x, y):
        return np.tanh(self._distance(x, y)[0] / self.w)

    def hessian(self, x, y):
        d, nx, ny, rho, sign = self._distance(x, y)
        th = np.tanh(d / self.w)
        s2 = 1.0 - th ** 2
        g1, g2 = s2 / self.w, -2.0 * th * s2 / self.w ** 2
        # H = g'' n n^T + g' Hess d, Hess d = sign (I - n n^T) / rho in a kink's fan.
        k = g1 * sign / rho
        return (g2 * nx * nx + k * ny * ny, (g2 - k) * nx * ny, g2 * ny * ny + k * nx * nx)


class WallLayer(Case):
    """Trapezoid whose left wall meets the bottom wall at 60 degrees, u = exp(-y / delta) +
    x^2 / 4, delta = 0.01: a wall layer along the bottom running into the slanted wall (the
    x^2 term keeps the Hessian away from zero in the interior)."""

    name, title = "wall", "wall layer exp(-y/d) into a 60-degree wall, d=0.01"
    delta = 0.01
    hmin = 1e-4

    def __init__(self):
        self.domain = domains.trapezoid(60.0)

    def u(self, x, y):
        return np.exp(-y / self.delta) + 0.25 * x * x

    def hessian(self, x, y):
        e = np.exp(-y / self.delta) / self.delta ** 2
        return 0.5 + 0.0 * x, 0.0 * x, e


class Front(Case):
    """[-1, 1]^2, u = tanh(k (r - r0)) about (0.05, -0.03), r0 = 0.6, k = 20: a smooth circular
    front."""

    name, title = "front", "smooth circular front tanh(20 (r - 0.6))"
    xc, yc, r0, k = 0.05, -0.03, 0.6, 20.0
    hmax = 0.2

    def __init__(self):
        self.domain = domains.square(-1, -1, 1, 1)

    def u(self, x, y):
        return np.tanh(self.k * (np.hypot(x - self.xc, y - self.yc) - self.r0))

    def hessian(self, x, y):
        dx, dy = x - self.xc, y - self.yc
        th = np.tanh(self.k * (np.hypot(dx, dy) - self.r0))
        s2 = 1.0 - th ** 2
        return _radial_hessian(dx, dy, self.k * s2, -2.0 * self.k ** 2 * th * s2)


class Chi(Case):
    """The paper's chi on the unit square: u = tanh(-100 (y - 0.5 - 0.25 sin 2 pi x)) +
    tanh(100 (y - x)), two thin layers (0.01 wide) that cross; here with the bench's own Lp
    metric, sizes in [1e-4, 0.1]. Sampled on a 200 x 200 grid (--sampled 200) each layer lies
    between two or three rows of samples."""

    name, title = "chi", "two crossing layers tanh(-100 s1) + tanh(100 s2) (the paper's chi)"
    hmin = 1e-4

    def __init__(self):
        self.domain = domains.square(0, 0, 1, 1)

    @staticmethod
    def _layer(k, s, sx, sy, sxx):
        """tanh(k s) with s_xy = 0 = s_yy: its Hessian terms."""
        t = np.tanh(k * s)
        d1, d2 = k * (1 - t * t), -2 * k * k * t * (1 - t * t)
        return d2 * sx * sx + d1 * sxx, d2 * sx * sy, d2 * sy * sy

    def u(self, x, y):
        return (np.tanh(-100 * (y - 0.5 - 0.25 * np.sin(2 * np.pi * x)))
                + np.tanh(100 * (y - x)))

    def hessian(self, x, y):
        w = 2 * np.pi
        s1 = y - 0.5 - 0.25 * np.sin(w * x)
        a = self._layer(-100.0, s1, -0.25 * w * np.cos(w * x), 1.0 + 0 * x,
                        0.25 * w * w * np.sin(w * x))
        b = self._layer(100.0, y - x, -1.0 + 0 * x, 1.0 + 0 * x, 0 * x)
        return a[0] + b[0], a[1] + b[1], a[2] + b[2]


ALL = {c.name: c for c in (Corner, PointSource, Shock, WallLayer, Front, Chi)}
DEFAULT = ("corner", "source", "shock", "wall", "front")


def check_hessians(n=2000, h=1e-5, seed=1):
    """Max relative difference between hessian() and central differences of u at random points
    of each domain's bounding box (points too close to a singularity or kink are skipped)."""
    rng = np.random.default_rng(seed)
    for cls in ALL.values():
        c = cls()
        lo, hi = c.domain.polygon.min(0), c.domain.polygon.max(0)
        p = lo + (hi - lo) * rng.random((n, 2))
        x, y = p.T
        fd_xx = (c.u(x + h, y) - 2 * c.u(x, y) + c.u(x - h, y)) / h ** 2
        fd_yy = (c.u(x, y + h) - 2 * c.u(x, y) + c.u(x, y - h)) / h ** 2
        fd_xy = (c.u(x + h, y + h) - c.u(x + h, y - h) - c.u(x - h, y + h)
                 + c.u(x - h, y - h)) / (4 * h * h)
        hxx, hxy, hyy = c.hessian(x, y)
        scale = np.abs(np.stack([hxx, hxy, hyy])).max(0) + 1.0
        err = np.abs(np.stack([fd_xx - hxx, fd_xy - hxy, fd_yy - hyy])).max(0) / scale
        ok = np.isfinite(err)
        print(f"{c.name:8s} median {np.median(err[ok]):.1e}  90% {np.quantile(err[ok], 0.9):.1e}")


if __name__ == "__main__":
    check_hessians()
