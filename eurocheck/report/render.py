"""Template -> HTML -> PDF (WeasyPrint)."""

from __future__ import annotations

import logging
from pathlib import Path

import jinja2

from eurocheck.resources import data_dir


def render_html(context: dict, template: str = "report.html.j2") -> str:
    templates = data_dir("templates")
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)), autoescape=jinja2.select_autoescape(["html", "j2"]), undefined=jinja2.StrictUndefined)
    css = (templates / "report.css").read_text(encoding="utf-8")
    return env.get_template(template).render(css=css, **context)


def write_pdf(html: str, path: Path) -> Path:
    # WeasyPrint and fontTools log font subsetting details at INFO/WARNING; they are not the user's concern
    for name in ("weasyprint", "fontTools"):
        logging.getLogger(name).setLevel(logging.ERROR)
    import weasyprint

    weasyprint.HTML(string=html, base_url=str(path.parent)).write_pdf(str(path))
    return path
