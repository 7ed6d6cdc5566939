"""The command line.

    eurocheck BRIDGE.toml [--out DIR] [--json FILE] [--no-pdf] [--budget FACTOR] [--workers N]
    eurocheck rules [SET ...] [--json FILE]
    eurocheck compare BRIDGE.toml [MORE.toml ...] [--sets ID ...] [--out DIR] [--json FILE] [--no-pdf] [--budget FACTOR] [--workers N]
    eurocheck study STUDY.toml [--scheduler ADDRESS] [--workers N] [--out DIR] [--json FILE] [--no-pdf] [--budget FACTOR]

Exit status:
    0    every applicable check passes (verdict PASS)
    1    a check fails or cannot be evaluated (verdict FAIL or NOT VERIFIED)
    2    bad input: a mistake in an input file, an unknown rule set, a command-line usage error, an
         estimated cost above the budget, or an output path that cannot or must not be written
         (a symbolic link, an input file); the message names the file, the key, what was expected
         and what was found
    3    an internal error of eurocheck (a bug, not the user's mistake); the message gives the
         version and the exception, EUROCHECK_TRACEBACK=1 prints the traceback
    130  interrupted (Ctrl-C)

Every command runs inside one boundary (`_boundary`), from reading the input to writing the last
file. The outputs are built in memory first and written only when all of them are ready
(eurocheck.safe_files), so a run that exits 2 or 3 leaves no new output file behind.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import traceback
import unicodedata
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import click
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

# Only light modules here: the analysis (numpy, scipy, numba: seconds to import) is imported inside
# the boundary, so that Ctrl-C or a broken install during start-up is handled like any other run.
from eurocheck import __version__, safe_files
from eurocheck.errors import InputError, Problem

if TYPE_CHECKING:
    from eurocheck import compare
    from eurocheck.config.loader import Case

EXIT_PASS, EXIT_NOT_PASSED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
#: Longest excerpt of an exception message in an internal-error report [characters].
_EXCERPT = 200
_TRACEBACK_VARIABLE = "EUROCHECK_TRACEBACK"
_STATUS_STYLE = {"PASS": "bold green", "FAIL": "bold red", "NOT EVALUATED": "bold yellow", "n/a": "dim", "—": "dim"}
_CONTEXT = {"help_option_names": ["-h", "--help"]}


def _consoles() -> tuple[Console, Console]:
    # emoji=False: user text such as ":x:" prints as typed; markup is escaped wherever text is printed
    out = Console(emoji=False) if sys.stdout.isatty() else Console(emoji=False, width=132)
    return out, Console(stderr=True, emoji=False)


def _plain(text: str) -> str:
    """`text` with control characters (terminal escape sequences) shown as escapes, markup escaped."""
    shown = "".join(c if c in "\n\t" or unicodedata.category(c) != "Cc" else ascii(c)[1:-1] for c in text)
    return escape(shown)


def _say(console: Console, text: str, style: str = "") -> None:
    console.print(f"[{style}]{_plain(text)}[/]" if style else _plain(text), highlight=False, soft_wrap=True)


def _error(err: Console, text: str) -> None:
    err.print(f"[bold red]error:[/] {_plain(text)}", highlight=False, soft_wrap=True)


def _internal_error(err: Console, exc: BaseException) -> None:
    if os.environ.get(_TRACEBACK_VARIABLE) == "1":
        traceback.print_exception(exc, file=sys.stderr)
    message = " ".join(str(exc).split())
    if len(message) > _EXCERPT:
        message = message[: _EXCERPT - 1] + "…"
    _error(err, f"internal error of eurocheck {__version__}, not a mistake in your input: {type(exc).__name__}: {message}")
    _say(err, f"Please report it: open an issue with the input file(s) and this message; set {_TRACEBACK_VARIABLE}=1 to see the traceback.")


def _unplaced_user_error(exc: Exception, source: Path | None) -> str | None:
    """The message of a user mistake raised without a Problem (a rule file, a solver refusing its
    inputs); None when `exc` is not one, i.e. an internal error."""
    try:
        from eurocheck.checks.expressions import ExpressionError, OutOfRange
        from eurocheck.checks.rules import RuleFileError
        from eurocheck.solver.moving_load import MovingLoadError
        from eurocheck.ttbi.errors3d import TTBIError
        from eurocheck.units import QuantityError
    except Exception:  # noqa: BLE001 - the package itself is broken: an internal error
        return None
    if isinstance(exc, RuleFileError):
        return str(exc)
    expected = {
        QuantityError: "a quantity of the right kind",
        ExpressionError: "rule expressions that evaluate to a finite number",
        OutOfRange: "values inside the range of the rule charts",
        MovingLoadError: "inputs the moving-load analysis can complete",
        TTBIError: "inputs the coupled (TTBI) simulation can complete",
    }
    for kind, text in expected.items():
        if isinstance(exc, kind):
            return str(Problem(str(source) if source is not None else "input", "", text, str(exc)))
    return None


def _interrupted(exc: BaseException) -> bool:
    """Whether Ctrl-C caused `exc`: compiled code (numba) that meets a pending KeyboardInterrupt
    raises SystemError "returned a result with an exception set", caused by the interrupt."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


@contextlib.contextmanager
def _boundary(err: Console, source: Path | None = None):
    """Everything a command does, from reading the input to writing the last file, runs in here.

    A user mistake prints its problems (file, key, expected, found) and exits 2; any other
    exception is an internal error (exit 3, no traceback unless EUROCHECK_TRACEBACK=1); Ctrl-C
    exits 130. `source` is the input file named for user errors raised without one.
    """
    try:
        yield
    except (click.exceptions.ClickException, click.exceptions.Exit, click.exceptions.Abort):
        raise  # click's own usage errors keep click's messages and exit status 2
    except InputError as exc:
        for problem in exc.problems:
            _error(err, str(problem))
        sys.exit(EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        if err.is_terminal:
            err.file.write("\n")  # after the "^C" the terminal echoed
        _say(err, "interrupted", "bold red")
        sys.exit(EXIT_INTERRUPTED)
    except Exception as exc:  # noqa: BLE001 - the one place that turns a bug into exit 3
        if _interrupted(exc):
            _say(err, "interrupted", "bold red")
            sys.exit(EXIT_INTERRUPTED)
        message = _unplaced_user_error(exc, source)
        if message is not None:
            _error(err, message)
            sys.exit(EXIT_BAD_INPUT)
        _internal_error(err, exc)
        sys.exit(EXIT_INTERNAL_ERROR)


def _budget_factor(ctx, param, value: float) -> float:
    if not (math.isfinite(value) and value > 0):
        raise click.BadParameter(f"expected a finite number above 0, such as 4; found {value}")
    return value


_budget_option = click.option(
    "--budget", "budget", type=float, default=1.0, show_default=True, metavar="FACTOR", callback=_budget_factor,
    help="Raise the work and memory budget by this factor.",
)  # fmt: skip


def _workers_count(ctx, param, value: int | None) -> None:
    # the sweeps of this command run on `value` processes (None: the usable cores), then as before
    from eurocheck import parallel_map

    before = parallel_map.configured_workers()
    parallel_map.configure(value)
    ctx.call_on_close(lambda: parallel_map.configure(before))


_workers_option = click.option(
    "--workers", type=click.IntRange(min=1), default=None, metavar="N", expose_value=False, callback=_workers_count,
    help="Processes for the sweeps (default: the usable cores; 1: serial). The results do not depend on it.",
)  # fmt: skip


def _enforce_budget(err: Console, cases: list[Case], budget: float) -> None:
    """Refuse (InputError, exit 2) a run whose estimated cost exceeds the budget; print the estimate."""
    from eurocheck import cost

    for case in cases:
        estimate = cost.enforce(case, budget)
        _say(err, f"cost estimate{f' ({case.variant})' if case.variant else ''}: {estimate.summary}")


def _input_files(sources: Iterable[Path], cases: Iterable[Case] = ()) -> list[Path]:
    """Every file the run reads: the files named on the command line and the side files they name."""
    files = list(sources)
    for case in cases:
        files.extend(getattr(case, "input_files", (case.path,)))
    return files


@contextlib.contextmanager
def _progress(err: Console, total: int, what: str, time_left: bool = False):
    # no refresh thread: a Ctrl-C handled on it while a compiled kernel runs crashes the process
    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn())
    columns += (TextColumn("left"), TimeRemainingColumn()) if time_left else ()
    with Progress(*columns, console=err, transient=True, auto_refresh=False) as bar:
        task = bar.add_task(_plain(what), total=total)
        bar.refresh()
        yield lambda name: bar.update(task, advance=1, description=_plain(f"{what}: {name} done"), refresh=True)


def _announced_compilation(err: Console):
    """A block in which the first-run compilation of the numba kernels is announced with its time."""
    from eurocheck import kernels

    return kernels.announced_compilation(lambda text: _say(err, text))


def _outputs(json_path: Path | None, json_document: Callable[[], dict], pdf_path: Path | None, pdf: Callable[[], bytes]) -> list[safe_files.Output]:
    """The JSON text and the PDF bytes, built in memory before any file is written.

    A JSON document with NaN or infinity raises ValueError: an internal error (exit 3).
    """
    outputs = []
    if json_path is not None:
        text = json.dumps(json_document(), indent=2, allow_nan=False) + "\n"
        outputs.append(safe_files.Output(json_path, text.encode("utf-8"), "--json"))
    if pdf_path is not None:
        outputs.append(safe_files.Output(pdf_path, pdf(), "", create_folder=True))
    return outputs


def _pdf_worker(no_pdf: bool):
    """The process that draws the PDF, started now so that it imports matplotlib and WeasyPrint
    while the analysis runs (eurocheck.report.pdf_worker); None with --no-pdf."""
    if no_pdf:
        return None
    from eurocheck.report import pdf_worker

    worker = pdf_worker.start()
    click.get_current_context().call_on_close(worker.close)
    return worker


def _targets(json_path: Path | None, pdf_path: Path | None) -> list[tuple[Path, str]]:
    return [(p, option) for p, option in ((json_path, "--json"), (pdf_path, "")) if p is not None]


def _write_outputs(err: Console, outputs: list[safe_files.Output], inputs: list[Path]) -> None:
    """Write every output or none; an unwritable or unsafe path is bad input (exit status 2)."""
    try:
        safe_files.write_all(outputs, inputs)
    except OSError as exc:
        raise InputError([Problem(str(exc.filename), "", "a path eurocheck can write", f"cannot write it ({exc.strerror or exc})")]) from None
    for output in outputs:
        _say(err, f"{'JSON' if output.option == '--json' else output.option or 'PDF'} written: {output.path}")


def _print_checks(console: Console, project_name: str, rows: list[dict], overall: str) -> None:
    table = Table(title=_plain(f"eurocheck: checks of {project_name}"), header_style="bold")
    for name, justify in (("Check", "left"), ("Clause", "left"), ("Value", "right"), ("Limit", "right"), ("Util.", "right"), ("Status", "left"), ("Governing case", "left")):
        table.add_column(name, justify=justify, overflow="fold")
    for r in rows:
        governing = r["governing"] + (f" ({r['reason']})" if r["reason"] else "")
        mark = (" [verify]" if r["confidence"] == "verify" else "") + (" [custom rule]" if r["origin"] == "user" else "")
        mark += f" [override: {r['override']}]" if r["override"] else ""
        cells = [escape(r["title"] + mark), escape(r["clause"]), escape(r["value"]), escape(r["limit"]), r["utilisation"]]
        table.add_row(*cells, f"[{_STATUS_STYLE[r['status']]}]{r['status']}[/]", escape(governing))
    console.print(table)
    _say(console, f"Verdict: {overall}", {"PASS": "bold green", "FAIL": "bold red"}.get(overall, "bold yellow"))


@click.command(context_settings=_CONTEXT, epilog="Other commands: 'eurocheck rules' lists the rule sets, 'eurocheck compare' compares rule sets or variants, 'eurocheck study' runs a population of cases.")
@click.argument("bridge_toml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), help="Folder for the PDF report (default: next to the input).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), help="Write the machine-readable result to this file.")
@click.option("--no-pdf", is_flag=True, help="Do not write the PDF report.")
@_budget_option
@_workers_option
@click.version_option(__version__, prog_name="eurocheck")
def check(bridge_toml: Path, out_dir: Path | None, json_path: Path | None, no_pdf: bool, budget: float) -> None:
    """Check the railway bridge described in BRIDGE_TOML and write its design-verification report."""
    out, err = _consoles()
    with _boundary(err, bridge_toml):
        _check(out, err, bridge_toml, out_dir, json_path, no_pdf, budget)


def _check(out: Console, err: Console, bridge_toml: Path, out_dir: Path | None, json_path: Path | None, no_pdf: bool, budget: float) -> None:
    worker = _pdf_worker(no_pdf)
    from eurocheck import analysis
    from eurocheck.checks import selection
    from eurocheck.checks.evaluate import evaluate, verdict
    from eurocheck.config.loader import load
    from eurocheck.report import context as report_context

    case = load(bridge_toml)
    rule_sets = selection.select(case)
    folder = out_dir if out_dir is not None else bridge_toml.resolve().parent
    pdf_path = None if no_pdf else folder / f"{bridge_toml.stem}-report.pdf"
    inputs = _input_files([bridge_toml], [case])
    safe_files.refuse_unsafe(_targets(json_path, pdf_path), inputs)  # before the analysis, not after
    for setting in case.defaults_applied:
        _say(err, f"default: {setting.key} = {setting.text}" + (f" ({setting.note})" if setting.note else ""))
    if case.variant_names:
        _say(err, f"note: the variants ({', '.join(case.variant_names)}) are analysed by 'eurocheck compare'; this run checks the bridge as given", "yellow")
    _enforce_budget(err, [case], budget)
    with _announced_compilation(err), _progress(err, len(case.trains), "coupled (TTBI) sweep" if case.method == "ttbi" else "moving-load sweep") as advance:
        result = analysis.run(case, progress=advance)
    checks = evaluate(rule_sets, result)
    overall = verdict(checks)
    _print_checks(out, case.project.name, report_context.check_rows(checks), overall)
    figure_6_9 = report_context.figure_6_9_summary(result, checks)
    if figure_6_9:
        _say(err, f"{figure_6_9['statement']} {figure_6_9['code_requires']}")
    for note in result.notes:
        _say(err, f"note: {note}", "yellow")
    outputs = _outputs(
        json_path,
        lambda: _results_json().result_document(result, checks),
        pdf_path,
        lambda: worker.pdf(report_context.build(result, checks, rule_sets), "report.html.j2"),
    )
    _write_outputs(err, outputs, inputs)
    sys.exit(EXIT_PASS if overall == "PASS" else EXIT_NOT_PASSED)


def _results_json():
    """eurocheck.results_json, imported only when --json asks for it (it imports pandas, ~0.3 s)."""
    from eurocheck import results_json

    return results_json


@click.command(context_settings=_CONTEXT)
@click.argument("set_ids", nargs=-1)
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), help="Write the rule sets and rules as JSON.")
def rules(set_ids: tuple[str, ...], json_path: Path | None) -> None:
    """List the shipped rule sets and their rules (all, or the sets SET_IDS)."""
    out, err = _consoles()
    with _boundary(err):
        _rules(out, err, set_ids, json_path)


def _rules(out: Console, err: Console, set_ids: tuple[str, ...], json_path: Path | None) -> None:
    from eurocheck.checks import selection

    shipped = selection.shipped_rule_sets()
    unknown = [s for s in set_ids if s not in shipped]
    if unknown:
        _say(err, f"error: unknown rule set(s) {', '.join(unknown)}; expected one of {', '.join(shipped)}", "bold red")
        sys.exit(EXIT_BAD_INPUT)
    chosen = [shipped[s] for s in (set_ids or shipped)]
    document = []
    for rule_set in chosen:
        table = Table(title=_plain(f"{rule_set.id}: {rule_set.title} ({Path(rule_set.file).name})"), header_style="bold", title_justify="left")
        for name in ("Rule", "Clause", "Quantity", "Limit", "Applies when", "Source", "Mark"):
            table.add_column(name, overflow="fold")
        records = []
        for rule in rule_set.rules:
            applies = "; ".join(f"{k} = {' or '.join(v)}" for k, v in rule.applies_when.items())
            if rule.requires is not None:
                applies = (applies + "; " if applies else "") + f"requires {rule.requires.text}"
            limit = f"{rule.comparator} {rule.limit_text}"
            table.add_row(*(escape(x) for x in (rule.id, rule.clause, rule.quantity, limit, applies or "always", rule.source, rule.confidence)))
            records.append(
                {"id": rule.id, "clause": rule.clause, "title": rule.title, "quantity": rule.quantity, "comparator": rule.comparator,
                 "limit": rule.limit_text, "applies_when": {k: list(v) for k, v in rule.applies_when.items()},
                 "requires": rule.requires.text if rule.requires is not None else None, "source": rule.source, "confidence": rule.confidence}
            )  # fmt: skip
        out.print(table)
        document.append({"id": rule_set.id, "title": rule_set.title, "standard": rule_set.standard, "file": Path(rule_set.file).name, "rules": records})
    outputs = _outputs(json_path, lambda: {"eurocheck_version": __version__, "rule_sets": document}, None, lambda: b"")
    _write_outputs(err, outputs, [Path(rule_set.file) for rule_set in shipped.values()])


def _print_comparison(console: Console, columns: list[compare.Column]) -> None:
    from eurocheck import compare
    from eurocheck.report import compare_context

    table = Table(title="eurocheck: comparison", header_style="bold")
    table.add_column("Check", overflow="fold")
    for column in columns:
        table.add_column(escape(column.name), overflow="fold")
    for row in compare_context.table_rows(columns):
        cells = [f"[{_STATUS_STYLE.get(c['status'], '')}]{escape(c['status'])}[/] {escape(c['value'])}" for c in row["cells"]]
        table.add_row(escape(row["title"] + (" [verify]" if row["confidence"] == "verify" else "")), *cells)
    table.add_section()
    for row in compare_context.response_rows(columns):
        table.add_row(escape(row["label"]), *(escape(c) for c in row["cells"]))
    table.add_section()
    table.add_row("Verdict", *(f"[{_STATUS_STYLE.get(c.verdict, 'bold yellow')}]{c.verdict}[/]" for c in columns))
    console.print(table)
    overall = compare.overall_verdict(columns)
    _say(console, f"Overall: {overall}", {"PASS": "bold green", "FAIL": "bold red"}.get(overall, "bold yellow"))


@click.command(context_settings=_CONTEXT)
@click.argument("bridge_tomls", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--sets", "set_ids", multiple=True, help="Rule set to compare (repeat); with one input file and no [[variants]]: one column per set.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), help="Folder for the PDF (default: next to the first input).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), help="Write the comparison as JSON.")
@click.option("--no-pdf", is_flag=True, help="Do not write the PDF report.")
@_budget_option
@_workers_option
def compare_command(bridge_tomls: tuple[Path, ...], set_ids: tuple[str, ...], out_dir: Path | None, json_path: Path | None, no_pdf: bool, budget: float) -> None:
    """Compare one bridge under several rule sets (--sets A --sets B), or several bridges: more
    input files, or the [[variants]] of one file, side by side."""
    out, err = _consoles()
    with _boundary(err, bridge_tomls[0]):
        _compare(out, err, bridge_tomls, set_ids, out_dir, json_path, no_pdf, budget)


def _compare(out: Console, err: Console, bridge_tomls: tuple[Path, ...], set_ids: tuple[str, ...], out_dir: Path | None, json_path: Path | None, no_pdf: bool, budget: float) -> None:
    worker = _pdf_worker(no_pdf)
    from eurocheck import compare
    from eurocheck.config.loader import load_variants
    from eurocheck.report import compare_context

    cases = [case for path in bridge_tomls for case in load_variants(path)]
    mode = compare.RULE_SETS if len(cases) == 1 else compare.VARIANTS
    first = bridge_tomls[0]
    folder = out_dir if out_dir is not None else first.resolve().parent
    pdf_path = None if no_pdf else folder / f"{first.stem}-comparison.pdf"
    inputs = _input_files(bridge_tomls, cases)
    safe_files.refuse_unsafe(_targets(json_path, pdf_path), inputs)  # before the analysis, not after
    _enforce_budget(err, cases, budget)
    if mode == compare.RULE_SETS:
        if cases[0].rules.sets is not None:
            _say(err, "note: the columns are the --sets given; rules.sets of the input file is not used", "yellow")
        with _announced_compilation(err), _progress(err, len(cases[0].trains), "moving-load sweep") as advance:
            columns = compare.by_rule_sets(cases[0], list(set_ids), progress=advance)
    else:
        with _announced_compilation(err), _progress(err, sum(len(c.trains) for c in cases), "moving-load sweeps") as advance:
            columns = compare.by_variants(cases, list(set_ids) or None, progress=advance)
    _print_comparison(out, columns)
    outputs = _outputs(
        json_path,
        lambda: _results_json().comparison_document(columns, mode),
        pdf_path,
        lambda: worker.pdf(compare_context.build(columns, mode), "compare.html.j2"),
    )
    _write_outputs(err, outputs, inputs)
    sys.exit(EXIT_PASS if compare.overall_verdict(columns) == "PASS" else EXIT_NOT_PASSED)


@click.command(context_settings=_CONTEXT)
@click.argument("study_toml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--scheduler", metavar="ADDRESS", help="Run on the Dask cluster whose scheduler is at ADDRESS (e.g. tcp://10.0.0.1:8786) instead of a local one.")
@click.option("--workers", type=click.IntRange(min=1), default=None, metavar="N", help="Worker processes of the local cluster (default: the usable cores). The results do not depend on it.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), help="Results folder (default: STUDY-results next to the study file).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), help="Write the study's summary as JSON.")
@click.option("--no-pdf", is_flag=True, help="Skip the study report (STUDY.pdf in the results folder).")
@_budget_option
def study_command(study_toml: Path, scheduler: str | None, workers: int | None, out_dir: Path | None, json_path: Path | None, no_pdf: bool, budget: float) -> None:
    """Run the study of STUDY_TOML (base bridge files and axes) on Dask; a rerun resumes."""
    out, err = _consoles()
    with _boundary(err, study_toml):
        from eurocheck.study.command import run_study

        run_study(out, err, study_toml, scheduler, workers, out_dir, json_path, no_pdf, budget)


COMMANDS = {"rules": rules, "compare": compare_command, "study": study_command}


def main() -> None:
    """`eurocheck BRIDGE.toml` checks a bridge; `eurocheck rules`, `eurocheck compare` and `eurocheck study` are commands."""
    args = sys.argv[1:]
    if args and args[0] in COMMANDS:
        COMMANDS[args[0]].main(args=args[1:], prog_name=f"eurocheck {args[0]}")
    else:
        check.main(args=args, prog_name="eurocheck")
