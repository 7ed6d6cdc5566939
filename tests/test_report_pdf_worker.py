"""The PDF drawn in a worker process, and figures as SVG images
(issue 12, item 3: the command line with the PDF in at most 3 s)."""

import urllib.request

import numpy as np
import pytest

from eurocheck.report import pdf_worker
from eurocheck.report.figures import Figure


def test_a_figure_prints_as_an_image_whose_data_url_is_its_svg():
    """User text with the characters a data URL and an attribute must escape ("%", "#", "&", '"')
    comes back unchanged from the URL, and the SVG text stays readable in the HTML."""
    name = 'A1 "50 %" #2 & <b>'
    figure = Figure("envelope_figure", ([(name, np.array([100.0, 200.0]), np.array([1.0, 2.0]))], "y"))
    html = figure.__html__()
    assert html.startswith('<img class="figure" src="data:image/svg+xml;charset=utf-8,<svg')
    url = html.removeprefix('<img class="figure" src="').removesuffix('">').replace("&quot;", '"').replace("&amp;", "&")
    assert '"' not in html.removeprefix('<img class="figure" src="').removesuffix('">')
    assert urllib.request.urlopen(url).read().decode("utf-8") == figure.svg().rstrip("\n")  # urllib drops the last newline


def test_a_failure_in_the_worker_is_an_exception_with_its_error_output():
    """(The PDF itself: tests/test_cli_and_outputs.py, test_pdf_goes_to_out_folder, through the worker.)"""
    html_context = {"columns": [], "rows": [], "responses": []}
    worker = pdf_worker.start()
    try:
        with pytest.raises(pdf_worker.PdfWorkerError, match="UndefinedError"):
            worker.pdf(html_context, "compare.html.j2")  # StrictUndefined: the template needs more keys
    finally:
        worker.close()


def test_a_worker_never_asked_for_its_pdf_ends_when_closed():
    worker = pdf_worker.start()
    worker.close()
    assert worker._process.returncode is not None


def test_a_check_s_value_wraps_before_its_unit_never_inside_it():
    """The summary table's value and limit cells (fixed columns) may wrap, at the space before the
    unit: a word joiner follows every solidus, so 'm/s²' has no break opportunity inside it
    (UAX #14 allows one after '/'). The text reads the same."""
    from eurocheck.report.render import _environment, whole_units

    assert whole_units("2.20 m/s²") == "2.20 m/\u2060s²" and whole_units("0.00631 mm") == "0.00631 mm"
    template = _environment().from_string("{{ value|whole_units }}")
    assert template.render(value="3.50 m/s²").replace("\u2060", "") == "3.50 m/s²"


def test_a_round_off_value_is_written_with_an_exponent():
    """A quantity below 1e-4 of its unit is written "4.40e-15 kN", not in fixed point: a
    symmetric 3D run's lateral force of 4.4e-15 kN took 20 characters and ran over the next column
    of the running-safety table (seen in the PDF of a ballasted 3D run); numbers above keep their
    fixed-point form."""
    from eurocheck.units import format_quantity

    assert format_quantity(4.4e-15, "kN") == "4.40e-15 kN"
    assert format_quantity(-4.12e-5, "m/s^2") == "-4.12e-05 m/s²"
    assert format_quantity(0.00631, "mm") == "0.00631 mm" and format_quantity(0.1, "m") == "0.100 m"
