"""eurocheck BRIDGE.toml [--out DIR] [--json FILE] [--no-pdf]

Exit status: 0 when every applicable check passes, 1 when a check fails or cannot be
evaluated (verdict FAIL or NOT VERIFIED), 2 on bad input.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from eurocheck import __version__, analysis, results_json
from eurocheck.checks.evaluate import evaluate, verdict
from eurocheck.checks.rules import RuleFileError, load_rule_sets
from eurocheck.config.loader import load
from eurocheck.errors import InputError
from eurocheck.report import context as report_context
from eurocheck.resources import shipped_rule_files

EXIT_PASS, EXIT_NOT_PASSED, EXIT_BAD_INPUT = 0, 1, 2
_STATUS_STYLE = {"PASS": "bold green", "FAIL": "bold red", "NOT EVALUATED": "bold yellow"}


def _print_table(console: Console, rows: list[dict], overall: str) -> None:
    table = Table(title="eurocheck: checks", show_lines=False, header_style="bold")
    for name, justify in (("Check", "left"), ("Clause", "left"), ("Value", "right"), ("Limit", "right"), ("Util.", "right"), ("Status", "left"), ("Governing case", "left")):
        table.add_column(name, justify=justify, overflow="fold")
    for r in rows:
        governing = r["governing"] + (f" ({r['reason']})" if r["reason"] else "")
        mark = " [verify]" if r["confidence"] == "verify" else ""
        cells = [escape(r["title"] + mark), escape(r["clause"]), escape(r["value"]), escape(r["limit"]), r["utilisation"]]
        table.add_row(*cells, f"[{_STATUS_STYLE[r['status']]}]{r['status']}[/]", escape(governing))
    console.print(table)
    style = {"PASS": "bold green", "FAIL": "bold red"}.get(overall, "bold yellow")
    console.print(f"Verdict: [{style}]{overall}[/]")


@click.command(context_settings={"help_option_names": ["-h", "--help"]})
@click.argument("bridge_toml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), help="Folder for the PDF report (default: next to the input).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), help="Write the machine-readable result to this file.")
@click.option("--no-pdf", is_flag=True, help="Do not write the PDF report.")
@click.version_option(__version__, prog_name="eurocheck")
def check(bridge_toml: Path, out_dir: Path | None, json_path: Path | None, no_pdf: bool) -> None:
    """Check the railway bridge described in BRIDGE_TOML and write its design-verification report."""
    out = Console() if sys.stdout.isatty() else Console(width=132)
    err = Console(stderr=True)
    try:
        case = load(bridge_toml)
        rule_sets = load_rule_sets(shipped_rule_files())
    except InputError as exc:
        for problem in exc.problems:
            err.print(f"[bold red]error:[/] {escape(str(problem))}", highlight=False, soft_wrap=True)
        sys.exit(EXIT_BAD_INPUT)
    except RuleFileError as exc:
        err.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        sys.exit(EXIT_BAD_INPUT)
    for setting in case.defaults_applied:
        text = f"default: {setting.key} = {setting.text}" + (f" ({setting.note})" if setting.note else "")
        err.print(escape(text), highlight=False, soft_wrap=True)

    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total} trains"), TimeElapsedColumn(), console=err, transient=True) as progress:
        task = progress.add_task("moving-load sweep", total=len(case.trains))

        def advance(train_name: str) -> None:
            progress.update(task, advance=1, description=f"moving-load sweep: {train_name} done")

        result = analysis.run(case, progress=advance)
    checks = evaluate(rule_sets, result)
    overall = verdict(checks)
    _print_table(out, report_context.check_rows(checks), overall)
    for note in result.notes:
        err.print(f"[yellow]note:[/] {escape(note)}", highlight=False, soft_wrap=True)

    target = json_path
    try:
        if json_path is not None:
            results_json.write(result, checks, json_path)
            err.print(escape(f"JSON written: {json_path}"), highlight=False, soft_wrap=True)
        if not no_pdf:
            from eurocheck.report import render

            folder = out_dir if out_dir is not None else bridge_toml.resolve().parent
            target = folder
            folder.mkdir(parents=True, exist_ok=True)
            target = folder / f"{bridge_toml.stem}-report.pdf"
            render.write_pdf(render.render_html(report_context.build(result, checks, rule_sets)), target)
            err.print(escape(f"PDF written: {target}"), highlight=False, soft_wrap=True)
    except OSError as exc:
        err.print(f"[bold red]error:[/] {escape(f'cannot write {target}: {exc.strerror or exc}')}", highlight=False, soft_wrap=True)
        sys.exit(EXIT_BAD_INPUT)
    sys.exit(EXIT_PASS if overall == "PASS" else EXIT_NOT_PASSED)


def main() -> None:
    check()
