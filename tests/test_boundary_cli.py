"""The command line's one boundary: user mistakes exit 2, bugs exit 3, Ctrl-C exits 130; safe
output files; user text printed as typed (issue 11, items 1 and 5)."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
from click.testing import CliRunner
from conftest import MINIMAL, ROOT

from eurocheck import __version__, analysis, cost, results_json
from eurocheck.checks import selection
from eurocheck.cli import check, compare_command, rules
from eurocheck.config import loader
from eurocheck.config.loader import load
from eurocheck.errors import InputError, Problem
from eurocheck.solver.moving_load import MovingLoadError


def _fail(exc: BaseException):
    def run(*args, **kwargs):
        raise exc

    return run


def test_internal_error_exits_3_with_version_and_no_traceback(write_toml, tmp_path, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(RuntimeError("solver state [bold]:x:[/bold] " + "y" * 500)))
    monkeypatch.delenv("EUROCHECK_TRACEBACK", raising=False)
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--json", str(tmp_path / "r.json")])
    assert run.exit_code == 3, run.output
    assert "internal error of eurocheck" in run.output and __version__ in run.output
    assert "not a mistake in your input" in run.output and "EUROCHECK_TRACEBACK=1" in run.output
    assert "RuntimeError: solver state [bold]:x:[/bold] y" in run.output  # escaped, not styled
    assert "y" * 300 not in run.output  # the message is cut short
    assert "Traceback" not in run.output
    assert not (tmp_path / "r.json").exists() and not list(tmp_path.glob("*.pdf"))


def test_internal_error_traceback_on_request(write_toml, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(ZeroDivisionError("float division by zero")))
    monkeypatch.setenv("EUROCHECK_TRACEBACK", "1")
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf"])
    assert run.exit_code == 3 and "Traceback" in run.output and "ZeroDivisionError" in run.output


def test_internal_error_in_compare_exits_3(write_toml, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(IndexError("index 3 is out of bounds")))
    run = CliRunner().invoke(compare_command, [str(write_toml(MINIMAL)), "--sets", "EN1990-A2", "--sets", "D51-proposal", "--no-pdf"])
    assert run.exit_code == 3 and "IndexError: index 3 is out of bounds" in run.output


def test_nan_in_the_json_is_an_internal_error_and_writes_nothing(write_toml, tmp_path, monkeypatch):
    monkeypatch.setattr(results_json, "result_document", lambda result, checks: {"deck_acceleration_max": float("nan")})
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--json", str(tmp_path / "r.json"), "--out", str(tmp_path / "pdf")])
    assert run.exit_code == 3 and "ValueError" in run.output, run.output
    assert not (tmp_path / "r.json").exists() and not (tmp_path / "pdf").exists()


def test_ctrl_c_exits_130_with_one_line(write_toml, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(KeyboardInterrupt()))
    for command, args in ((check, ["--no-pdf"]), (compare_command, ["--sets", "EN1990-A2", "--sets", "D51-proposal", "--no-pdf"])):
        run = CliRunner().invoke(command, [str(write_toml(MINIMAL)), *args])
        assert run.exit_code == 130, run.output
        assert [line for line in run.output.splitlines() if line.strip()][-1] == "interrupted"
        assert "Traceback" not in run.output and "Aborted" not in run.output


def test_ctrl_c_inside_compiled_code_exits_130(write_toml, monkeypatch):
    """numba code that meets a pending Ctrl-C raises SystemError caused by the KeyboardInterrupt."""

    def run(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as interrupt:
            raise SystemError("CPUDispatcher(<function integrate3d_track>) returned a result with an exception set") from interrupt

    monkeypatch.setattr(analysis, "run", run)
    run_ = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf"])
    assert run_.exit_code == 130 and "internal error" not in run_.output, run_.output


def test_solver_error_without_a_key_names_the_input_file(write_toml, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(MovingLoadError("no retained mode moves the requested output points")))
    path = write_toml(MINIMAL)
    run = CliRunner().invoke(check, [str(path), "--no-pdf"])
    assert run.exit_code == 2, run.output
    assert f"{path}: expected inputs the moving-load analysis can complete; found no retained mode moves" in run.output


def test_symlink_at_the_json_path_is_refused_and_its_target_untouched(write_toml, tmp_path, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(AssertionError("the analysis must not start")))
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    link = tmp_path / "r.json"
    link.symlink_to(victim)
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf", "--json", str(link)])
    assert run.exit_code == 2 and "symbolic link" in run.output, run.output
    assert victim.read_text() == "keep me" and link.is_symlink()


def test_symlink_at_the_pdf_path_is_refused_and_its_target_untouched(write_toml, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    reports = tmp_path / "reports"
    reports.mkdir()
    (reports / "bridge-report.pdf").symlink_to(victim)
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--out", str(reports), "--json", str(tmp_path / "r.json")])
    assert run.exit_code == 2 and "symbolic link" in run.output, run.output
    assert victim.read_text() == "keep me" and (reports / "bridge-report.pdf").is_symlink()
    assert not (tmp_path / "r.json").exists()


def test_json_onto_the_input_file_is_refused(write_toml, tmp_path, monkeypatch):
    monkeypatch.setattr(analysis, "run", _fail(AssertionError("the analysis must not start")))
    path = write_toml(MINIMAL)
    (tmp_path / "alias.toml").hardlink_to(path)
    for target in (path, tmp_path / "." / "bridge.toml", tmp_path / "alias.toml"):
        run = CliRunner().invoke(check, [str(path), "--no-pdf", "--json", str(target)])
        assert run.exit_code == 2 and "is read by this run" in run.output, run.output
        assert path.read_text() == MINIMAL
    run = CliRunner().invoke(compare_command, [str(path), "--sets", "EN1990-A2", "--sets", "D51-proposal", "--no-pdf", "--json", str(path)])
    assert run.exit_code == 2 and path.read_text() == MINIMAL


def test_json_onto_a_side_file_is_refused(write_toml, tmp_path, monkeypatch):
    """Every file the loader lists in Case.input_files is protected, not only bridge.toml."""
    monkeypatch.setattr(analysis, "run", _fail(AssertionError("the analysis must not start")))
    side = tmp_path / "modes.csv"
    side.write_text("x,phi\n")
    real_load = loader.load

    def load_with_side_file(path):
        case = real_load(path)
        object.__setattr__(case, "input_files", (path, side))  # as the loader lists them
        return case

    monkeypatch.setattr(loader, "load", load_with_side_file)
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf", "--json", str(side)])
    assert run.exit_code == 2 and "is read by this run" in run.output, run.output
    assert side.read_text() == "x,phi\n"


def test_json_onto_a_shipped_rule_file_is_refused():
    shipped = next(iter(selection.shipped_rule_sets().values()))
    before = Path(shipped.file).read_bytes()
    run = CliRunner().invoke(rules, ["--json", str(shipped.file)])
    assert run.exit_code == 2 and "is read by this run" in run.output, run.output
    assert Path(shipped.file).read_bytes() == before


def test_json_and_pdf_at_one_path_is_refused(write_toml, tmp_path):
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--out", str(tmp_path), "--json", str(tmp_path / "bridge-report.pdf")])
    assert run.exit_code == 2 and "already an output of this run" in run.output, run.output
    assert not (tmp_path / "bridge-report.pdf").exists()


def test_no_json_left_when_the_pdf_cannot_be_written(write_toml, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--json", str(tmp_path / "r.json"), "--out", str(blocker / "sub")])
    assert run.exit_code == 2 and "cannot write" in run.output, run.output
    assert not (tmp_path / "r.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bridge.toml", "file"]  # no temporary file either


def test_nothing_written_when_the_input_is_invalid(write_toml, tmp_path):
    path = write_toml(MINIMAL.replace('span = "20 m"', 'span = "20 kg"'))
    run = CliRunner().invoke(check, [str(path), "--json", str(tmp_path / "r.json"), "--out", str(tmp_path / "reports")])
    assert run.exit_code == 2 and "[bridge.span]" in run.output, run.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bridge.toml"]


def test_outputs_replace_older_files_and_keep_a_readable_mode(write_toml, tmp_path):
    target = tmp_path / "r.json"
    target.write_text("old")
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf", "--json", str(target)])
    assert run.exit_code in (0, 1), run.output
    assert json.loads(target.read_text())["verdict"] in ("PASS", "FAIL", "NOT VERIFIED")
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask  # as open() would give, not mkstemp's 0600
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bridge.toml", "r.json"]


def test_markup_and_emoji_codes_in_user_text_print_as_typed(write_toml):
    name = ":x: [bold]Bridge[/bold] [/] \\u001b[2J"
    text = MINIMAL.replace('name = "Test bridge"', f'name = "{name}"').replace('use = ["HSLM-A1"]', "use = []")
    text += '[[trains.custom]]\nname = ":warning: [red]pair"\naxles = [["0 m", "170 kN"], ["3 m", "170 kN"]]\n'
    run = CliRunner().invoke(check, [str(write_toml(text)), "--no-pdf"])
    assert run.exit_code in (0, 1), run.output
    assert ":x: [bold]Bridge[/bold] [/] \\x1b[2J" in run.output  # the escape character shown, not sent
    assert "\x1b" not in run.output and "❌" not in run.output
    assert ":warning: [red]pair" in run.output  # the governing train of the table


def test_markup_in_an_error_message_prints_as_typed(write_toml):
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL.replace('span = "20 m"', 'span = ":x: [/bold]"')))])
    assert run.exit_code == 2 and ":x: [/bold]" in run.output and "❌" not in run.output, run.output


def test_mathtext_train_name_in_the_report(write_toml, tmp_path):
    text = MINIMAL + '[[trains.custom]]\nname = "$x^$"\naxles = [["0 m", "170 kN"], ["3 m", "170 kN"]]\n'
    text += '[[trains.custom]]\nname = \'$\\frac{1}{0}$\'\naxles = [["0 m", "170 kN"], ["4 m", "170 kN"]]\n'
    run = CliRunner().invoke(check, [str(write_toml(text)), "--out", str(tmp_path / "reports")])
    assert run.exit_code in (0, 1), run.output
    assert (tmp_path / "reports" / "bridge-report.pdf").read_bytes()[:5] == b"%PDF-"


def test_budget_factor_reaches_the_cost_bound_and_its_summary_is_printed(write_toml, monkeypatch):
    calls = []

    def enforce(case, budget=1.0):
        calls.append(budget)
        return SimpleNamespace(summary="about 1.2e9 operations, 85 MB", work=1.2e9, memory_bytes=85e6)

    monkeypatch.setattr(cost, "enforce", enforce)
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf", "--budget", "4"])
    assert run.exit_code in (0, 1), run.output
    assert calls == [4.0] and "cost estimate: about 1.2e9 operations, 85 MB" in run.output


def test_cost_above_the_budget_stops_before_the_analysis(write_toml, tmp_path, monkeypatch):
    def enforce(case, budget=1.0):
        raise InputError([Problem(str(case.path), "analysis.speed_step", "a run within the budget", "about 1e13 operations")])

    monkeypatch.setattr(cost, "enforce", enforce)
    monkeypatch.setattr(analysis, "run", _fail(AssertionError("the analysis must not start")))
    for command, args in ((check, []), (compare_command, ["--sets", "EN1990-A2", "--sets", "D51-proposal"])):
        run = CliRunner().invoke(command, [str(write_toml(MINIMAL)), *args, "--json", str(tmp_path / "r.json")])
        assert run.exit_code == 2 and "[analysis.speed_step] expected a run within the budget" in run.output, run.output
        assert not (tmp_path / "r.json").exists()


@pytest.mark.parametrize("factor", ["0", "-1", "nan", "inf", "many"])
def test_budget_factor_must_be_finite_and_positive(write_toml, factor):
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL)), "--no-pdf", "--budget", factor])
    assert run.exit_code == 2 and "--budget" in run.output, run.output


def test_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bridge.toml"
    path.write_bytes(b"\xef\xbb\xbf" + MINIMAL.encode("utf-8"))
    case = load(path)
    assert case.project.name == "Test bridge" and case.span == 20.0


def test_start_up_imports_no_analysis_module():
    """The analysis (seconds to import) loads inside the boundary, so Ctrl-C during start-up
    exits 130 too instead of printing a traceback."""
    probe = "import sys, eurocheck.cli; print(sorted(m for m in ('eurocheck.analysis', 'numpy', 'scipy') if m in sys.modules))"
    found = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.strip()
    assert found == "[]"


@pytest.mark.parametrize("side_file", ["truss_modes.csv", "suburban-emu.csv"])
def test_json_onto_a_modes_or_train_file_of_an_example_is_refused(tmp_path, monkeypatch, side_file):
    monkeypatch.setattr(analysis, "run", _fail(AssertionError("the analysis must not start")))
    folder = tmp_path / "truss"
    shutil.copytree(ROOT / "examples" / "truss-55m-modal", folder)
    before = (folder / side_file).read_bytes()
    run = CliRunner().invoke(check, [str(folder / "bridge.toml"), "--no-pdf", "--json", str(folder / side_file)])
    assert run.exit_code == 2 and "is read by this run" in run.output, run.output
    assert (folder / side_file).read_bytes() == before


def test_ctrl_c_during_a_ttbi_crossing_exits_130_without_a_crash(tmp_path):
    """A real SIGINT while the TTBI kernel compiles (a fresh numba cache) or runs: exit 130 and
    one line. Raised inside numba's compiler callbacks it was swallowed (the run went on, exit 1)
    or crashed the process (segmentation fault)."""
    import signal
    import time

    command = [sys.executable, "-c", "from eurocheck.cli import main; main()", str(ROOT / "examples/d51-slab-25m-ttbi/bridge.toml"), "--no-pdf"]
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    run = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = []
    for line in run.stderr:  # the cost line is printed just before the sweep starts
        seen.append(line)
        if line.startswith("cost estimate"):
            break
    time.sleep(2.0)
    run.send_signal(signal.SIGINT)
    rest = run.stderr.read()
    assert run.wait(timeout=60) == 130, "".join(seen) + rest
    assert rest.strip().splitlines()[-1] == "interrupted"
