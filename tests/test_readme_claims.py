"""The statements of examples/*/README.md that are not already asserted by test_examples.py, and the
record of the inputs actually run in the JSON (resolved_inputs)."""

import json

import pytest
from click.testing import CliRunner
from conftest import MINIMAL, ROOT, SHARES_EXAMPLE_ANALYSES

from eurocheck.cli import check, compare_command

D51 = ROOT / "examples"

# InBridge4EU D5.1 (seed 002), Table 1: span [m] -> EI [GN m2]; section 4.2: the critical HSLM-A train
D51_EI = {10: "12.5", 15: "36", 20: "65.1", 25: "152.0", 30: "211.0"}
D51_CRITICAL = {10: "HSLM-A7", 15: "HSLM-A7", 20: "HSLM-A1", 25: "HSLM-A3", 30: "HSLM-A9"}


def _run(path, tmp_path) -> dict:
    json_path = tmp_path / "result.json"
    run = CliRunner().invoke(check, [str(path), "--no-pdf", "--json", str(json_path)])
    assert run.exit_code in (0, 1), run.output
    return json.loads(json_path.read_text())


def _peak_train(document: dict) -> str:
    peak: dict[str, float] = {}
    for row in document["envelopes"]:
        peak[row["train"]] = max(peak.get(row["train"], 0.0), row["deck_acceleration_max"])
    return max(peak, key=peak.get)


@pytest.mark.parametrize(
    "extra, method",
    [
        ("", "moving_load"),
        ('\n[ttbi]\napproach = "30 m"\n', "ttbi"),
    ],
)
def test_resolved_inputs_name_the_method_that_was_run(write_toml, tmp_path, extra, method):
    """Regression: a TTBI run was recorded as analysis.method = "moving_load" in the JSON."""
    text = MINIMAL.replace('method = "moving_load"', f'method = "{method}"') + extra
    if method == "ttbi":
        text = text.replace('speed_min = "200 km/h"', 'speed_min = "300 km/h"')
    document = _run(write_toml(text), tmp_path)
    assert document["resolved_inputs"]["analysis"]["method"] == method
    assert (document["ttbi"] is not None) == (method == "ttbi")


@pytest.mark.parametrize("span", sorted(D51_EI))
def test_d51_tabulated_ei_changes_the_critical_train_at_25_and_30_m_only(span, tmp_path):
    """examples/d51-slab-*/README.md: with D5.1 Table 1's EI instead of its FE frequency n0 the
    moving-load sweep (150-400 km/h) still finds the critical train of D5.1 section 4.2 for the
    10, 15 and 20 m bridges, but HSLM-A4 (25 m) and HSLM-A10 (30 m) instead of HSLM-A3 and HSLM-A9."""
    text = (D51 / f"d51-slab-{span}m" / "bridge.toml").read_text()
    lines = [f'bending_stiffness = "{D51_EI[span]} GN*m^2"' if line.startswith("natural_frequency") else line for line in text.splitlines()]
    path = tmp_path / "bridge.toml"
    path.write_text("\n".join(lines) + "\n")
    document = _run(path, tmp_path)
    expected = {25: "HSLM-A4", 30: "HSLM-A10"}.get(span, D51_CRITICAL[span])
    assert _peak_train(document) == expected


# span [m] -> the variant's peak deck acceleration [m/s2], its train and speed [km/h] (this version's
# results, regression guards like those of test_examples.py)
D51_AT_384 = {10: (3.854, "HSLM-A6", 384.0), 15: (4.055, "HSLM-A6", 381.0), 20: (4.022, "HSLM-A1", 384.0)}


@SHARES_EXAMPLE_ANALYSES
@pytest.mark.parametrize("span", sorted(D51_AT_384))
def test_d51_short_spans_fail_only_because_the_range_goes_to_400_kmh(span, tmp_path, shared_example_analyses):
    """examples/d51-slab-10m, -15m, -20m: the 5 m/s2 ballastless limit fails in the 150-400 km/h range
    of D5.1 (seed 002, section 2.2) but passes up to the EN 1991-2 6.4.6.2(1) maximum speed
    1.2 x 320 = 384 km/h, the variant of each bridge.toml shown by `eurocheck compare`."""
    out = tmp_path / "c.json"
    run = CliRunner().invoke(compare_command, [str(D51 / f"d51-slab-{span}m" / "bridge.toml"), "--no-pdf", "--json", str(out)])
    assert run.exit_code == 1, run.output
    doc = json.loads(out.read_text())
    assert [c["name"] for c in doc["columns"]] == ["bridge", "EN 1991-2 default speed_max (1.2 x 320 km/h)"]
    assert doc["columns"][1]["variant_changes"] == ["analysis.speed_max = 384 km/h"]
    row = next(r for r in doc["rows"] if r["id"] == "topic:deck-acceleration")
    as_given, at_384 = row["cells"]
    assert as_given["id"] == at_384["id"] == "EN1990-A2.deck-acceleration.ballastless"
    assert as_given["status"] == "FAIL" and as_given["value"] > 5.0
    value, train, speed = D51_AT_384[span]
    assert at_384["status"] == "PASS"
    assert at_384["value"] == pytest.approx(value, rel=1e-3)
    assert at_384["governing"]["train"] == train and at_384["governing"]["speed_kmh"] == pytest.approx(speed)
