"""Benchmark: the command line as a whole process, and its first-run compilation (not a test).

Issue 12 goals: `eurocheck <20 m case> --no-pdf` at most 1.5 s as a whole process, with the PDF at
most 3 s; the first run on a fresh install at most 8 s of compilation, announced. The 20 m case
is benchmarks/startup_20m.toml (the sweep of benchmarks/hslm_sweep.py as a bridge.toml).

    python benchmarks/startup_cli.py [--case TOML] [--repeat N] [--pdf-repeat N] [--skip-first-run | --first-run-only]

1. one warm-up run (fills the numba and pint caches), then the whole process `python -m eurocheck
   CASE --no-pdf` and with the PDF, best and median of N runs (the machine is shared: the best is
   the least disturbed); with the PDF, a worker process (eurocheck.report.pdf_worker) imports
   matplotlib and WeasyPrint on a second core while the analysis runs, so the wall time needs a
   free core (the load average is printed) and the CPU time counts both processes;
2. the heavy modules a --no-pdf run imports;
3. the first run on a fresh install: a fresh, empty NUMBA_CACHE_DIR and XDG_CACHE_HOME (the pint
   cache), wall time of the whole process, the announced compile time and every kernel compiled
   with its signature and time.

Every run has Python's bytecode caches, as a user's Python writes them (PYTHONDONTWRITEBYTECODE,
which some sandboxes set, is taken out of the runs' environment: without the caches each start
compiles eurocheck's 120 modules again, 0.3 s on a slow machine).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CASE = HERE / "startup_20m.toml"
HEAVY = ("numba", "scipy", "scipy.linalg", "scipy.interpolate", "scipy.sparse", "scipy.signal", "scipy.stats", "pandas", "matplotlib", "weasyprint")

# Runs the command line in-process with a second compile watch that records every kernel compiled.
_RECORD_COMPILATIONS = """
import dataclasses, json, sys
from eurocheck import cli, kernels
sys.argv = ["eurocheck", *sys.argv[1:]]
with kernels.announced_compilation(lambda text: None) as watch:
    try:
        cli.main()
    except SystemExit:
        pass
with open(__RECORD__, "w") as f:
    json.dump({"seconds": watch.seconds, "cpu_seconds": watch.cpu_seconds, "compilations": [dataclasses.asdict(c) for c in watch.compilations]}, f)
"""

_IMPORTED = """
import json, sys
from eurocheck import cli
sys.argv = ["eurocheck", *sys.argv[1:]]
try:
    cli.main()
except SystemExit:
    pass
print(json.dumps([m for m in HEAVY if m in sys.modules]), file=sys.__stdout__)
"""


def _user_environment(**settings: str) -> dict[str, str]:
    env = {name: value for name, value in os.environ.items() if name != "PYTHONDONTWRITEBYTECODE"}
    return {**env, **settings}


def _run(args: list[str], env: dict | None = None) -> tuple[float, subprocess.CompletedProcess, float]:
    """Wall time [s], the finished process, and its CPU time (user + system, threads included) [s]."""
    env = env or _user_environment()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, check=False)  # exit 1 is a FAIL verdict
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):
        sys.exit(f"eurocheck exited {done.returncode}:\n{done.stderr}")
    return elapsed, done, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _timed(args: list[str], repeat: int) -> list[tuple[float, float]]:
    return [(wall, cpu) for wall, _, cpu in (_run(args) for _ in range(repeat))]


def _line(what: str, runs: list[tuple[float, float]], goal: float) -> str:
    wall, cpu = [w for w, _ in runs], [c for _, c in runs]
    return (f"{what:<30} wall best {min(wall):5.2f} s, median {statistics.median(wall):5.2f} s; "
            f"CPU best {min(cpu):5.2f} s; {len(runs)} runs (goal <= {goal} s wall)")


def first_run(case: Path, out: str) -> None:
    """A run on empty numba and pint caches: whole-process time, announcement, kernels compiled."""
    with tempfile.TemporaryDirectory() as numba_cache, tempfile.TemporaryDirectory() as home_cache:
        env = _user_environment(NUMBA_CACHE_DIR=numba_cache, XDG_CACHE_HOME=home_cache)
        elapsed, done, cpu = _run(["-m", "eurocheck", str(case), "--no-pdf", "--out", out], env)
        announced = [line for line in done.stderr.splitlines() if "compil" in line]
        print(f"first run, fresh caches: whole process {elapsed:.2f} s wall, {cpu:.2f} s CPU")
        for line in announced:
            print(f"  terminal: {line}")
    with tempfile.TemporaryDirectory() as numba_cache, tempfile.TemporaryDirectory() as home_cache:
        record = Path(home_cache) / "compilations.json"
        env = _user_environment(NUMBA_CACHE_DIR=numba_cache, XDG_CACHE_HOME=home_cache)
        code = _RECORD_COMPILATIONS.replace("__RECORD__", repr(str(record)))
        _run(["-c", code, str(case), "--no-pdf", "--out", out], env)
        found = json.loads(record.read_text())
    print(f"kernels compiled (second fresh run, in-process): {found['seconds']:.2f} s wall, {found['cpu_seconds']:.2f} s CPU in all (goal <= 8 s)")
    print("  eurocheck kernels, callees indented under their callers, times include the callees "
          "(numba's own overloads, e.g. np.empty, are left out of the list but in the times):")
    for c in found["compilations"]:
        if c["kernel"].startswith("eurocheck."):
            print(f"  {'  ' * c['depth']}{c['seconds']:6.2f} s ({c['cpu_seconds']:5.2f} s CPU)  {c['kernel'].removeprefix('eurocheck.')}({c['signature'][:100]})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=Path, default=CASE)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--pdf-repeat", type=int, default=3)
    parser.add_argument("--skip-first-run", action="store_true")
    parser.add_argument("--first-run-only", action="store_true")
    args = parser.parse_args()
    if args.first_run_only:
        with tempfile.TemporaryDirectory() as out:
            return first_run(args.case, out)
    with tempfile.TemporaryDirectory() as out:
        no_pdf = ["-m", "eurocheck", str(args.case), "--no-pdf", "--out", out]
        with_pdf = ["-m", "eurocheck", str(args.case), "--out", out]
        _run(with_pdf)  # warm-up: numba and pint caches filled, files in the OS cache
        print(f"case: {args.case}; load average before the runs {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        print(_line("eurocheck CASE --no-pdf", _timed(no_pdf, args.repeat), 1.5))
        print(_line("eurocheck CASE (with the PDF)", _timed(with_pdf, args.pdf_repeat), 3.0))
        _, done, _ = _run(["-c", _IMPORTED.replace("HEAVY", repr(HEAVY)), str(args.case), "--no-pdf", "--out", out])
        print(f"heavy modules imported by --no-pdf: {', '.join(json.loads(done.stdout.splitlines()[-1])) or 'none'}")
        if not args.skip_first_run:
            first_run(args.case, out)


if __name__ == "__main__":
    main()
