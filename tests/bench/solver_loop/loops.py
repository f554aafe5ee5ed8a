"""The adaptation loops a solver runs, and the figures of one row.

metric_loop: call k sends the exact metric (or, for amesh-field, u) at mesh k-1's vertices and
continues on the output. doubling_loop: one call per complexity N, each from the previous mesh.
Each tool's output is rebuilt by Domain.finish() before it is measured or sent again.
"""

import os

import numpy as np

import measure
import medit
from tools import ToolError


def figures(mesh, case, metric, max_nv):
    """The row's figures for `mesh` against the closed form and the exact `metric`; only N
    beyond max_nv vertices (the quadrature would take minutes)."""
    nv = len(mesh["xy"])
    row = {"nv": nv}
    if nv > max_nv:
        return row
    l2, linf = measure.interpolation_error(mesh, case.u)
    lm = measure.edge_lengths(mesh, metric.at)
    row.update(l2=l2, linf=linf, l2n=l2 * nv, lmax=float(lm.max()), lmean=float(lm.mean()),
               obtuse=measure.obtuse_percent(mesh))
    notes = []
    if mesh["lost_corners"]:
        notes.append(f"{mesh['lost_corners']} corner(s) lost")
    defect = measure.area_defect(mesh, case.domain)
    if defect > 1e-6:
        notes.append(f"area off by {defect:.1e}")
    if (mesh["edge_ref"] == 0).any():
        notes.append(f"{int((mesh['edge_ref'] == 0).sum())} boundary edges off the polygon")
    row["note"] = "; ".join(notes)
    return row


def _call(tool, case, metric, mesh, workdir, job):
    """Runs `tool` once on `mesh`: (clean output mesh, wall seconds, amesh report)."""
    xy = mesh["xy"]
    data = metric.at(xy) if tool.needs == "metric" else case.u(xy[:, 0], xy[:, 1])
    raw, wall, report = tool.run(workdir, mesh, data, job)
    return case.domain.finish(raw), wall, report


def _own_lmax(report):
    """amesh's own max metric edge length (against the metric it interpolated), or None."""
    try:
        return float(report["edge_len_metric"]["max"])
    except (TypeError, KeyError):
        return None


def run_loop(tool, case, metrics, start, workdir, save_dir, max_nv, norm):
    """Calls tool once per entry of `metrics` (ExactMetric objects), each from the previous
    call's mesh; yields one row (dict) per call. Stops after a failed or oversized call."""
    mesh = start
    for k, metric in enumerate(metrics, 1):
        job = {"complexity": metric.n_target, "hmin": case.hmin, "hmax": case.hmax,
               "norm": norm}
        row = {"call": k, "target": metric.n_target}
        try:
            mesh, wall, report = _call(tool, case, metric, mesh, workdir, job)
        except ToolError as e:
            row["note"] = f"FAILED: {e}"
            yield row
            return
        row.update(time=wall, own_lmax=_own_lmax(report))
        row.update(figures(mesh, case, metric, max_nv))
        if save_dir:
            os.makedirs(save_dir, exist_ok=True)
            medit.write_mesh(os.path.join(save_dir, f"call{k}.mesh"), mesh)
        if row["nv"] > max_nv:
            row["note"] = f"N > --max-nv {max_nv}: not measured, loop stopped"
            yield row
            return
        yield row


def slope(rows, last=4):
    """Least-squares slope of log L2 against log N over the last `last` measured rows."""
    pts = [(r["nv"], r["l2"]) for r in rows if "l2" in r][-last:]
    if len(pts) < 2:
        return float("nan")
    n, e = np.log(np.array(pts)).T
    return float(np.polyfit(n, e, 1)[0])
