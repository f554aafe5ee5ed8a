#!/usr/bin/python3
"""The convergence table and pictures of the Poisson adaptation loop, from amesh_poisson_loop's
--csv (adapted and uniform rows) and --mesh-out files (python3-matplotlib, python3-numpy).

  plot_convergence.py --csv convergence.csv --mesh final_mesh.txt --out-dir client/examples/results

Writes poisson_convergence.png (L2 and H1 errors against N, adapted and uniform, with the N^-1
and N^-1/2 slopes), poisson_final_mesh.png (the last adapted mesh, whole and zoomed on the layer)
and prints the Markdown table with the slope of the last four adapted iterations and the
uniform / adapted ratios.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def slope(rows, key="l2"):
    x = np.log([float(r["vertices"]) for r in rows])
    y = np.log([float(r[key]) for r in rows])
    return float(np.polyfit(x, y, 1)[0])


def read_mesh(path):
    with open(path) as f:
        nv, nt = (int(t) for t in f.readline().split())
        data = np.loadtxt(f, max_rows=nv)
        f.seek(0)
    tri = np.loadtxt(path, skiprows=1 + nv, dtype=np.int64).reshape(-1, 3)
    if len(tri) != nt:
        raise SystemExit("%s: %d triangles, expected %d" % (path, len(tri), nt))
    return data[:, :2], data[:, 2], tri


def edges_of(tri):
    e = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", required=True)
    ap.add_argument("--mesh")
    ap.add_argument("--out-dir", default=".")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    ad = [r for r in rows if r["kind"] == "adapted"]
    un = [r for r in rows if r["kind"] == "uniform"]

    # The table.
    interp = "l2_interp" in (ad[0] if ad else {})
    print("| it | N adapted | C | L2 adapted | H1 adapted |%s time/it (s) | N uniform | L2 uniform "
          "| H1 uniform | L2 uniform/adapted |" % (" L2 of u - I_h u |" if interp else ""))
    print("|---:|---:|---:|---:|---:|%s---:|---:|---:|---:|---:|" % ("---:|" if interp else ""))
    for i, r in enumerate(ad):
        t = float(r["solve_seconds"]) + float(r["adapt_seconds"])
        line = "| %s | %s | %s | %.3e | %.3e | %.2f |" % (
            r["iteration"], r["vertices"], "-" if float(r["complexity"]) == 0 else
            "%.0f" % float(r["complexity"]), float(r["l2"]), float(r["h1"]), t)
        if interp:
            line = line[:line.rindex("%.2f" % t) - 1] + " %.3e | %.2f |" % (float(r["l2_interp"]), t)
        if i < len(un):
            u = un[i]
            line += " %s | %.3e | %.3e | %.1f |" % (u["vertices"], float(u["l2"]), float(u["h1"]),
                                                   float(u["l2"]) / float(r["l2"]))
        print(line)
    if len(ad) >= 4:
        print("\nL2 slope over the last four adapted iterations (N %s..%s): %.3f"
              % (ad[-4]["vertices"], ad[-1]["vertices"], slope(ad[-4:])))
        if "l2_interp" in ad[0]:
            print("slope of the interpolation error ||u - I_h u||_L2 on the same meshes: %.3f"
                  % slope(ad[-4:], "l2_interp"))
    if len(un) >= 4:
        print("L2 slope of the uniform grids over the same range: %.3f" % slope(un[-4:]))

    # Errors against N.
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for rs, name, mk in ((ad, "adapted", "o"), (un, "uniform", "s")):
        if not rs:
            continue
        n = np.array([float(r["vertices"]) for r in rs])
        ax.loglog(n, [float(r["l2"]) for r in rs], mk + "-", label="L2, " + name)
        ax.loglog(n, [float(r["h1"]) for r in rs], mk + "--", label="H1 seminorm, " + name,
                  alpha=0.7)
        if name == "adapted" and "l2_interp" in rs[0]:
            ax.loglog(n, [float(r["l2_interp"]) for r in rs], "^:", ms=4, alpha=0.8,
                      label="L2 of u - I_h u (interpolant), adapted")
    if len(ad) >= 4:
        n = np.array([float(r["vertices"]) for r in ad[-4:]])
        e0 = float(ad[-4]["l2"])
        ax.loglog(n, 0.5 * e0 * (n / n[0]) ** -1.0, "k:", label="N^-1")
        h0 = float(ad[-4]["h1"])
        ax.loglog(n, 0.5 * h0 * (n / n[0]) ** -0.5, "k-.", label="N^-1/2", alpha=0.6)
    ax.set_xlabel("vertices N")
    ax.set_ylabel("error")
    ax.set_title("-Δu = f, u = tanh(100(y - 0.5 - 0.25 sin 2πx))")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = os.path.join(a.out_dir, "poisson_convergence.png")
    fig.savefig(p, dpi=120)
    print("wrote " + p)

    if a.mesh:
        xy, u, tri = read_mesh(a.mesh)
        e = edges_of(tri)
        fig, axs = plt.subplots(1, 2, figsize=(12, 6))
        for ax, box, title in ((axs[0], (0, 1, 0, 1), "final adapted mesh, N = %d" % len(xy)),
                               (axs[1], (0.22, 0.28, 0.72, 0.78), "zoom on the layer at x = 0.25")):
            x0, x1, y0, y1 = box
            pad = 0.3 * (x1 - x0)
            inside = ((xy[e[:, 0], 0] >= x0 - pad) & (xy[e[:, 0], 0] <= x1 + pad)
                      & (xy[e[:, 0], 1] >= y0 - pad) & (xy[e[:, 0], 1] <= y1 + pad))
            seg = xy[e[inside]]
            ax.add_collection(LineCollection(seg, linewidths=0.15 if box[1] == 1 else 0.4,
                                             colors="k"))
            xs = np.linspace(0, 1, 400)
            ax.plot(xs, 0.5 + 0.25 * np.sin(2 * math.pi * xs), "r-", lw=0.6, alpha=0.5)
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_aspect("equal")
            ax.set_title(title)
        fig.tight_layout()
        p = os.path.join(a.out_dir, "poisson_final_mesh.png")
        fig.savefig(p, dpi=110)
        print("wrote " + p)


if __name__ == "__main__":
    main()
