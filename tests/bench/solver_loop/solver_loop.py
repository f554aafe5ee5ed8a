#!/usr/bin/env python3
"""Solver-loop benchmark: adaptation loops the way solvers run them, amesh beside BAMG and
mmg2d on the same inputs (see README.md in this folder).

    python3 solver_loop.py --mmg2d PATH/mmg2d_O3 --csv rows.csv --out-dir meshes
"""

import argparse
import csv
import math
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import cases  # noqa: E402
import loops  # noqa: E402
import tools  # noqa: E402
from metric import ExactMetric  # noqa: E402

REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
FAMILIES = {"amesh": ["amesh", "amesh-field"], "bamg": ["bamg", "bamg-r1.3"],
            "mmg2d": ["mmg2d", "mmg2d-hgrad-1"]}
PEERS = ("bamg", "bamg-r1.3", "mmg2d", "mmg2d-hgrad-1")
DOUBLING_TOOLS = ("amesh", "bamg", "mmg2d")
COLUMNS = ["case", "loop", "tool", "call", "target", "nv", "l2", "linf", "l2n", "lmax",
           "lmean", "obtuse", "time", "own_lmax", "note"]


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--cases", default=",".join(cases.DEFAULT),
                   help="comma-separated, of: " + ", ".join(cases.ALL))
    p.add_argument("--tools", default="amesh,bamg,mmg2d",
                   help="families (amesh, bamg, mmg2d: each with its variants) or single rows: "
                        + ", ".join(sum(FAMILIES.values(), [])))
    p.add_argument("--calls", type=int, default=5, help="calls per loop (default 5)")
    p.add_argument("--complexity", type=float, default=4000.0,
                   help="target N = integral of sqrt(det M) (default 4000)")
    p.add_argument("--norm", type=float, default=2.0,
                   help="Lp norm of the metric, p (inf = L-infinity; default 2)")
    p.add_argument("--amax", type=float, default=1e3, help="anisotropy cap h_max/h_min (1000)")
    p.add_argument("--start-n", type=int, default=16,
                   help="start mesh: an n x n grid per patch of the domain (default 16)")
    p.add_argument("--doubling", default="500,1000,2000,4000,8000,16000",
                   help="complexities of the doubling loop (corner, source); '' = none")
    p.add_argument("--amesh", default=None,
                   help="amesh CLI (default: build/release/client/cli/amesh, else PATH)")
    p.add_argument("--server", default=None, help="HOST:PORT of an amesh server (else --local)")
    p.add_argument("--bamg", default=None, help="ffbamg (default: PATH)")
    p.add_argument("--mmg2d", default=None, help="mmg2d_O3 (default: PATH)")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per call (900)")
    p.add_argument("--max-nv", type=int, default=1_000_000,
                   help="a larger output is not measured and ends its loop (1000000)")
    p.add_argument("--sampled", type=int, default=0,
                   help="also one call per tool from an N x N grid per patch (corner, source: "
                        "the singular sample clipped at hmin), vertex counts and figures against "
                        "the metric loop's last (0 = skip; 160: ~77k vertices on the L-shape)")
    p.add_argument("--csv", default=None, help="write every row here")
    p.add_argument("--out-dir", default=None, help="keep the meshes (and tools' files) here")
    return p.parse_args(argv)


def make_tools(args):
    """The Tool objects asked for; prints which are unavailable."""
    wanted = []
    for t in args.tools.split(","):
        t = t.strip()
        wanted += FAMILIES.get(t, [t])
    amesh = args.amesh or tools.find_amesh(REPO)
    bamg = args.bamg or tools.find_on_path("ffbamg")
    mmg = args.mmg2d or tools.find_on_path("mmg2d_O3", "mmg2d")
    made, missing = [], []
    for name in wanted:
        if name.startswith("amesh"):
            if amesh and os.access(amesh, os.X_OK):
                cls = tools.AmeshField if name == "amesh-field" else tools.AmeshMetric
                made.append(cls(amesh, args.timeout, args.server))
                continue
            missing.append(f"{name} (no amesh CLI: --amesh PATH)")
        elif name.startswith("bamg"):
            if bamg:
                made.append(tools.Bamg(bamg, args.timeout, 1.3 if name == "bamg-r1.3" else 0))
                continue
            missing.append(f"{name} (ffbamg not on PATH: --bamg PATH)")
        elif name.startswith("mmg2d"):
            if mmg and os.access(mmg, os.X_OK):
                made.append(tools.Mmg2d(mmg, args.timeout, name == "mmg2d-hgrad-1"))
                continue
            missing.append(f"{name} (mmg2d not found: --mmg2d PATH)")
        else:
            sys.exit(f"unknown tool {name!r}")
    for exe, what in ((amesh, "amesh"), (bamg, "ffbamg"), (mmg, "mmg2d")):
        if exe and os.path.exists(exe):
            stamp = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(os.path.getmtime(exe)))
            print(f"# {what}: {exe} (modified {stamp})")
    for m in missing:
        print(f"# not run: {m}")
    return made


def fmt(v, spec):
    """A table cell: '-' for missing values."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return format(v, spec)


HEADER = (f"{'tool':14s} {'call':>4s} {'N_tgt':>6s} {'N':>8s} {'L2':>9s} {'Linf':>9s} "
          f"{'L2xN':>8s} {'maxl':>6s} {'meanl':>6s} {'>120%':>6s} {'time_s':>7s} "
          f"{'own_maxl':>8s}  note")


def print_row(r):
    print(f"{r['tool']:14s} {r['call']:4d} {fmt(r.get('target'), '6.0f')} "
          f"{fmt(r.get('nv'), '8d')} {fmt(r.get('l2'), '9.3e')} {fmt(r.get('linf'), '9.3e')} "
          f"{fmt(r.get('l2n'), '8.3f')} {fmt(r.get('lmax'), '6.2f')} {fmt(r.get('lmean'), '6.3f')} "
          f"{fmt(r.get('obtuse'), '6.2f')} {fmt(r.get('time'), '7.2f')} "
          f"{fmt(r.get('own_lmax'), '8.2f')}  {r.get('note', '')}", flush=True)


def summary(case, rows, calls):
    """Per tool: L2xN at the last call over the first, and against the best peer's last call;
    N against the peers' mean at the same call."""
    by = {}
    for r in rows:
        by.setdefault(r["tool"], {})[r["call"]] = r
    last = {t: v.get(calls, {}) for t, v in by.items()}
    peers = {t: r["l2n"] for t, r in last.items() if t in PEERS and "l2n" in r}
    best = min(peers.items(), key=lambda kv: kv[1]) if peers else None
    peer_nv = [r["nv"] for t, r in last.items() if t in PEERS and "nv" in r]
    print(f"summary {case.name} (call {calls}):" + (
        f" best peer {best[0]} L2xN {best[1]:.3f}" if best else " no peer ran"))
    for t, v in by.items():
        first, end = v.get(1, {}), v.get(calls, {})
        grow = end["l2n"] / first["l2n"] if "l2n" in end and "l2n" in first else float("nan")
        rel = end["l2n"] / best[1] if best and "l2n" in end else float("nan")
        nrel = (end["nv"] / (sum(peer_nv) / len(peer_nv)) if peer_nv and "nv" in end
                else float("nan"))
        print(f"  {t:14s} L2xN call{calls}/call1 {fmt(grow, '6.3f')}   vs best peer "
              f"{fmt(rel, '6.3f')}   N vs peers' mean {fmt(nrel, '6.3f')}")


def run_sampled(case, args, tool_list, root, metric, loop_rows):
    """The metric sampled once on a fine uniform background (the singular point's own vertex
    clipped at hmin, its neighbours hundreds of times coarser), one call per tool: does the
    vertex count follow the field? Compared with each tool's metric loop at its last call (the
    exact metric at the tool's own vertices), and with amesh's loop as the field's count."""
    bg = case.domain.coarse_mesh(args.sampled)
    print(f"\n-- {case.name}: the metric sampled on a {args.sampled} x {args.sampled} grid per "
          f"patch ({len(bg['xy'])} vertices), one call each")
    print(HEADER)
    last = {r["tool"]: r for r in loop_rows if r.get("call") == args.calls and "nv" in r}
    exact = last.get("amesh", {}).get("nv")
    out = []
    for tool in (t for t in tool_list if t.needs == "metric"):
        keep = os.path.join(root, case.name, "sampled", tool.name)
        for r in loops.run_loop(tool, case, [metric], bg, os.path.join(keep, "work"),
                                args.out_dir and keep, args.max_nv, args.norm):
            r.update(case=case.name, loop="sampled", tool=tool.name)
            print_row(r)
            out.append(r)
    for r in out:
        if "nv" not in r:
            continue
        own = last.get(r["tool"], {}).get("nv")
        vs_own = f"{r['nv'] / own:6.3f}" if own else "     -"
        vs_exact = f"{r['nv'] / exact:6.3f}" if exact else "     -"
        print(f"  {r['tool']:<14} N sampled / its loop's {vs_own}   / amesh loop's {vs_exact}")
    return out


def run_case(case, args, tool_list, root):
    """The metric and field loops of one case, its summary, and (corner, source) the doubling
    loop; prints the rows and returns them."""
    metric = ExactMetric(case, args.complexity, args.norm, args.amax)
    start = case.domain.coarse_mesh(args.start_n)
    print(f"\n== {case.name}: {case.title}; hmin {case.hmin:g}, hmax {case.hmax:g}, "
          f"c = {metric.c:.4g}, start mesh {len(start['xy'])} vertices")
    print(HEADER)
    rows = []
    for tool in tool_list:
        keep = os.path.join(root, case.name, tool.name)
        for r in loops.run_loop(tool, case, [metric] * args.calls, start,
                                os.path.join(keep, "work"), args.out_dir and keep,
                                args.max_nv, args.norm):
            r.update(case=case.name, loop="field" if tool.needs == "field" else "metric",
                     tool=tool.name)
            print_row(r)
            rows.append(r)
    summary(case, rows, args.calls)
    if args.sampled > 0:
        rows += run_sampled(case, args, tool_list, root, metric, rows)
    levels = [float(x) for x in args.doubling.split(",") if x.strip()]
    if not (case.singular and levels):
        return rows
    print(f"\n-- {case.name}: complexity doubling (metric loop, one call per N)")
    print(HEADER)
    metrics = [metric.scaled(n) for n in levels]
    for tool in (t for t in tool_list if t.name in DOUBLING_TOOLS):
        keep = os.path.join(root, case.name, "doubling", tool.name)
        drows = []
        for r in loops.run_loop(tool, case, metrics, start, os.path.join(keep, "work"),
                                args.out_dir and keep, args.max_nv, args.norm):
            r.update(case=case.name, loop="doubling", tool=tool.name)
            print_row(r)
            drows.append(r)
        print(f"  {tool.name}: slope of log L2 vs log N over the last four: "
              f"{loops.slope(drows):.3f} (optimal -1)")
        rows += drows
    return rows


def main(argv=None):
    args = parse_args(argv)
    tool_list = make_tools(args)
    scratch = tempfile.TemporaryDirectory() if not args.out_dir else None
    root = args.out_dir or scratch.name
    p_txt = "L-inf" if math.isinf(args.norm) else f"L{args.norm:g}"
    print(f"# metric: {p_txt} Hessian metric of the exact Hessian, N = {args.complexity:g} "
          f"after clipping, anisotropy <= {args.amax:g}; calls per loop: {args.calls}")
    t_start = time.perf_counter()
    rows = []
    for name in args.cases.split(","):
        rows += run_case(cases.ALL[name.strip()](), args, tool_list, root)
    print(f"\n# total {time.perf_counter() - t_start:.0f} s")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, COLUMNS, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
    if scratch:
        scratch.cleanup()

if __name__ == "__main__":
    main()
