"""Template -> HTML -> PDF (WeasyPrint)."""

from __future__ import annotations

import functools
import logging
from pathlib import Path

import jinja2

from eurocheck.resources import data_dir


@functools.lru_cache(maxsize=1)
def _environment() -> jinja2.Environment:
    # one environment per process: it keeps the compiled templates (the PDF worker compiles them
    # while the analysis runs)
    templates = data_dir("templates")
    environment = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)), autoescape=jinja2.select_autoescape(["html", "j2"]), undefined=jinja2.StrictUndefined)
    environment.filters["whole_units"] = whole_units
    return environment


def whole_units(text: str) -> str:
    """`text` with a word joiner (U+2060) after every solidus: a value that wraps in its table
    column breaks at the space before its unit, never inside 'm/s²'."""
    return str(text).replace("/", "/\u2060")


def render_html(context: dict, template: str = "report.html.j2") -> str:
    """The report's HTML; the figures of `context` (eurocheck.report.figures.Figure) are drawn here."""
    css = (data_dir("templates") / "report.css").read_text(encoding="utf-8")
    return _environment().get_template(template).render(css=css, **context)


def pdf_bytes(html: str, font_config=None) -> bytes:
    """The PDF of `html`, in memory: the command line writes it only once every output is ready.

    Relative links resolve in the templates folder, never in the output or input folder.
    `font_config` (weasyprint.text.fonts.FontConfiguration) may carry the fonts a previous
    document loaded.
    """
    weasyprint = import_weasyprint()
    return weasyprint.HTML(string=html, base_url=str(data_dir("templates"))).write_pdf(font_config=font_config)


def import_weasyprint():
    """WeasyPrint, quiet."""
    # WeasyPrint and fontTools log font subsetting details at INFO/WARNING; they are not the user's concern
    for name in ("weasyprint", "fontTools"):
        logging.getLogger(name).setLevel(logging.ERROR)
    import weasyprint

    return weasyprint


def write_pdf(html: str, path: Path) -> Path:
    """Write the PDF of `html` to `path` (temporary file and rename; see eurocheck.safe_files)."""
    from eurocheck import safe_files

    safe_files.write_all([safe_files.Output(Path(path), pdf_bytes(html), "")], inputs=())
    return path
