"""The mesh generators as subprocesses: one call = write the inputs, run, read the output.

Every tool gets the same clean mesh (medit.write_mesh) and either the exact metric at its
vertices or u at its vertices (amesh's field mode). `run` returns the raw output mesh, the wall
time of the process (its file I/O included) and, for amesh, its own quality report.
"""

import json
import os
import shutil
import subprocess
import time

import medit


class ToolError(RuntimeError):
    """A call that failed (exit code, timeout, no output)."""


class Tool:
    """Base: `name` (the row label), `needs` ("metric" or "field")."""

    name, needs = "", "metric"

    def __init__(self, exe, timeout):
        self.exe, self.timeout = exe, timeout

    def command(self, workdir, mesh, data, job):
        """Writes the input files into workdir; returns (argv, output mesh path)."""
        raise NotImplementedError

    def run(self, workdir, mesh, data, job):
        """One call: (output mesh dict, wall seconds, amesh's report or None)."""
        os.makedirs(workdir, exist_ok=True)
        self._wait_for_exe()
        argv, out = self.command(workdir, mesh, data, job)
        if os.path.exists(out):
            os.remove(out)
        log = os.path.join(workdir, self.name + ".log")
        t0 = time.perf_counter()
        try:
            with open(log, "w") as f:
                rc = subprocess.run(argv, cwd=workdir, stdout=f, stderr=subprocess.STDOUT,
                                    timeout=self.timeout).returncode
        except subprocess.TimeoutExpired as e:
            raise ToolError(f"killed after {self.timeout:g} s") from e
        wall = time.perf_counter() - t0
        if rc != 0 or not os.path.exists(out):
            with open(log) as f:
                tail = " ".join(f.read().split()[-25:])
            raise ToolError(f"exit {rc}: {tail}")
        return medit.read_mesh(out), wall, self.report(workdir)

    def report(self, workdir):
        return None

    def _wait_for_exe(self, patience=300.0):
        """Waits up to `patience` s for a binary that is briefly missing (being rebuilt)."""
        t0 = time.perf_counter()
        while not os.access(self.exe, os.X_OK):
            if time.perf_counter() - t0 > patience:
                raise ToolError(f"{self.exe} missing for {patience:g} s")
            time.sleep(5.0)


class AmeshMetric(Tool):
    """amesh adapt --metric: the exact metric per vertex of the background."""

    name = "amesh"

    def __init__(self, exe, timeout, server=None):
        super().__init__(exe, timeout)
        self.server = server

    def _base(self, workdir):
        where = ["--server", self.server] if self.server else ["--local"]
        return [self.exe, "adapt", *where, "--mesh", "bg.mesh", "--out", "out.mesh", "-q",
                "--stats", "stats.json"]

    def command(self, workdir, mesh, data, job):
        medit.write_mesh(os.path.join(workdir, "bg.mesh"), mesh)
        medit.write_sol(os.path.join(workdir, "bg.sol"), data, 3)
        return self._base(workdir) + ["--metric", "bg.sol"], os.path.join(workdir, "out.mesh")

    def report(self, workdir):
        """amesh's own report (against its interpolated metric), or None."""
        try:
            with open(os.path.join(workdir, "stats.json")) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None


class AmeshField(AmeshMetric):
    """amesh adapt --field: u per vertex; amesh recovers the Hessian and builds the Lp metric
    (--norm, --complexity, --field-hmin/--field-hmax = the case's bounds)."""

    name, needs = "amesh-field", "field"

    def command(self, workdir, mesh, data, job):
        medit.write_mesh(os.path.join(workdir, "bg.mesh"), mesh)
        medit.write_sol(os.path.join(workdir, "u.sol"), data, 1)
        norm = "inf" if job["norm"] == float("inf") else f"{job['norm']:g}"
        argv = self._base(workdir) + ["--field", "u.sol", "--norm", norm,
                                      "--complexity", f"{job['complexity']:g}",
                                      "--field-hmin", f"{job['hmin']:g}",
                                      "--field-hmax", f"{job['hmax']:g}"]
        return argv, os.path.join(workdir, "out.mesh")


class Bamg(Tool):
    """ffbamg -v 1 -nbv 2000000 -b in.mesh -M in.mtr -o out.mesh [-ratio R]."""

    def __init__(self, exe, timeout, ratio=0.0):
        super().__init__(exe, timeout)
        self.ratio = ratio
        self.name = f"bamg-r{ratio:g}" if ratio else "bamg"

    def command(self, workdir, mesh, data, job):
        medit.write_mesh(os.path.join(workdir, "in.mesh"), mesh)
        medit.write_mtr(os.path.join(workdir, "in.mtr"), data)
        argv = [self.exe, "-v", "1", "-nbv", "2000000", "-b", "in.mesh", "-M", "in.mtr",
                "-o", "out.mesh"]
        if self.ratio:
            argv += ["-ratio", f"{self.ratio:g}"]
        return argv, os.path.join(workdir, "out.mesh")


class Mmg2d(Tool):
    """mmg2d_O3 in.mesh -sol in.sol -out out.mesh [-hgrad -1] (default options otherwise)."""

    def __init__(self, exe, timeout, no_gradation=False):
        super().__init__(exe, timeout)
        self.no_gradation = no_gradation
        self.name = "mmg2d-hgrad-1" if no_gradation else "mmg2d"

    def command(self, workdir, mesh, data, job):
        medit.write_mesh(os.path.join(workdir, "in.mesh"), mesh)
        medit.write_sol(os.path.join(workdir, "in.sol"), data, 3)
        argv = [self.exe, "in.mesh", "-sol", "in.sol", "-out", "out.mesh"]
        if self.no_gradation:
            argv += ["-hgrad", "-1"]
        return argv, os.path.join(workdir, "out.mesh")


def find_amesh(repo_root):
    """build/release/client/cli/amesh under the repository root, else `amesh` on PATH."""
    p = os.path.join(repo_root, "build", "release", "client", "cli", "amesh")
    return p if os.access(p, os.X_OK) else shutil.which("amesh")


def find_on_path(*names):
    """The first of `names` found on PATH, or None."""
    for n in names:
        p = shutil.which(n)
        if p:
            return p
    return None
