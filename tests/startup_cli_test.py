"""Start-up of the command line (issue 12, item 3): only what the command needs is imported, and
the first-run compilation of the numba kernels is announced with its time."""

import json
import subprocess
import sys
from pathlib import Path

import numba

from eurocheck import kernels

ROOT = Path(__file__).resolve().parents[1]


@numba.njit  # no cache: it compiles in every process, for every new argument type
def _twice(x):
    return 2 * x


def test_compilation_is_announced_before_it_starts_and_timed_after():
    said = []
    with kernels.announced_compilation(said.append) as watch:
        assert _twice(1.5) == 3.0
        assert said == [kernels.ANNOUNCEMENT]  # said before the block ends, at the compilation
        assert _twice(2) == 4  # a second signature: compiled, not announced again
    assert len(said) == 2 and said[1].startswith("solver kernels compiled in ") and "(2 kernel call signatures)" in said[1]
    assert [c.kernel for c in watch.compilations if c.depth == 0] == [f"{__name__}._twice"] * 2
    assert watch.seconds == sum(c.seconds for c in watch.compilations if c.depth == 0) > 0


def test_nothing_is_said_when_every_kernel_is_already_compiled():
    _twice(3.0)
    said = []
    with kernels.announced_compilation(said.append) as watch:
        assert _twice(4.0) == 8.0
    assert said == [] and watch.compilations == []


_IMPORTS_OF_A_CHECK = """
import json, sys
from pathlib import Path
from eurocheck import analysis, cli
from eurocheck.checks import selection
from eurocheck.checks.evaluate import evaluate, verdict
from eurocheck.config.loader import load
from eurocheck.report import context
case = load(Path(sys.argv[1]))
selection.select(case)
print(json.dumps(sorted(sys.modules)))
"""


def test_a_moving_load_check_without_pdf_imports_no_report_or_ttbi_libraries():
    """What `eurocheck BRIDGE.toml --no-pdf` imports before its analysis runs: no matplotlib or
    WeasyPrint (only for the PDF), no pandas (only for --json), no scipy.signal and no TTBI
    solver (only for method = "ttbi"), no scipy.linalg or scipy.sparse (FE girders and TTBI
    tracks only; the simple span's modes are closed forms) and no Dask (pint would import it
    whenever it is installed; only `eurocheck study` needs it)."""
    bridge = ROOT / "benchmarks" / "startup_20m.toml"
    done = subprocess.run([sys.executable, "-c", _IMPORTS_OF_A_CHECK, str(bridge)], capture_output=True, text=True, check=True)
    imported = set(json.loads(done.stdout.splitlines()[-1]))
    assert "eurocheck.analysis" in imported and "eurocheck.config.loader" in imported
    for heavy in ("matplotlib", "weasyprint", "pandas", "scipy.signal", "scipy.stats", "eurocheck.ttbi.simulate", "eurocheck.results_json",
                  "scipy.linalg", "scipy.sparse", "dask"):
        assert heavy not in imported, heavy


def test_no_module_imports_pint_before_units_does():
    """pint imports Dask (0.3 s) whenever it is installed, unless eurocheck.units imports it first
    (units._import_pint_without_dask): a module that imported pint itself, first, brought Dask
    back into every command that reached it (`eurocheck rules` through eurocheck.checks)."""
    code = "import sys; import eurocheck.checks.evaluate, eurocheck.checks.selection; print('dask' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"
    direct = [p for p in (ROOT / "eurocheck").rglob("*.py") if p.name != "units.py" and any(
        line.startswith(("import pint", "from pint")) for line in p.read_text(encoding="utf-8").splitlines())]
    assert direct == []
