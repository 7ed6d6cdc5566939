"""Every examples/*/bridge.toml runs through the command line; its key numbers are asserted.

The D5.1 slab bridges are checked against InBridge4EU D5.1 (seed 002), section 4.2: the critical
HSLM-A train of each bridge by moving loads (A7, A7, A1, A3, A9), each exceeding the 5 m/s2
ballastless limit in the 150-400 km/h range, and section 5.3: the 25 m bridge is most resonant
with HSLM-A3 at 390 km/h. Acceleration and deflection values are this version's results, kept
as regression guards (relative 1e-3); the solver itself is validated in test_moving_load_validation.
"""

import json

import pytest
from click.testing import CliRunner

from eurocheck.cli import check
from conftest import EXAMPLES, ROOT

# folder: (verdict, {check id suffix: (status, value, train, speed_kmh)})
EXPECTED = {
    "d51-slab-10m": ("FAIL", {"ballastless": ("FAIL", 5.1436, "HSLM-A7", 400.0), "L600": ("PASS", 2.1740, None, None)}),
    "d51-slab-15m": ("FAIL", {"ballastless": ("FAIL", 5.6236, "HSLM-A7", 399.0), "L600": ("PASS", 3.0278, None, None)}),
    "d51-slab-20m": ("FAIL", {"ballastless": ("FAIL", 7.3308, "HSLM-A1", 400.0), "L600": ("PASS", 4.4801, None, None)}),
    "d51-slab-25m": ("FAIL", {"ballastless": ("FAIL", 6.2304, "HSLM-A3", 390.0), "L600": ("PASS", 4.3358, None, None)}),
    "d51-slab-30m": ("FAIL", {"ballastless": ("FAIL", 6.5485, "HSLM-A9", 390.0), "L600": ("PASS", 5.9669, None, None)}),
    "viaduct-25m": ("PASS", {"ballasted": ("PASS", 3.3017, "HSLM-A9", 281.0), "L600": ("PASS", 3.8744, None, None)}),
    "scb-15": ("FAIL", {"ballasted": ("FAIL", 13.912, "HSLM-A8", 357.0), "L600": ("PASS", 9.7058, None, None)}),
}


def test_every_example_has_expectations():
    assert {p.name for p in EXAMPLES} == set(EXPECTED)
    for folder in EXAMPLES:
        assert (folder / "README.md").is_file(), f"{folder.name} has no README.md"


@pytest.mark.parametrize("folder", EXAMPLES, ids=lambda p: p.name)
def test_example(folder, tmp_path):
    verdict, checks = EXPECTED[folder.name]
    json_path = tmp_path / "result.json"
    run = CliRunner().invoke(check, [str(folder / "bridge.toml"), "--out", str(tmp_path), "--json", str(json_path)])
    assert run.exit_code == (0 if verdict == "PASS" else 1), run.output
    document = json.loads(json_path.read_text())
    assert document["verdict"] == verdict
    by_suffix = {c["id"].rsplit(".", 1)[-1]: c for c in document["checks"]}
    assert set(by_suffix) == set(checks)
    for suffix, (status, value, train, speed) in checks.items():
        record = by_suffix[suffix]
        assert record["status"] == status
        assert record["value"] == pytest.approx(value, rel=1e-3)
        if train is not None:
            assert record["governing"]["train"] == train
            assert record["governing"]["speed_kmh"] == pytest.approx(speed)
    pdf = tmp_path / "bridge-report.pdf"
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 50_000


@pytest.mark.parametrize(
    "folder, critical",
    [("d51-slab-10m", "HSLM-A7"), ("d51-slab-15m", "HSLM-A7"), ("d51-slab-20m", "HSLM-A1"), ("d51-slab-25m", "HSLM-A3"), ("d51-slab-30m", "HSLM-A9")],
)
def test_d51_critical_train(folder, critical, tmp_path):
    """InBridge4EU D5.1 (seed 002), section 4.2 and Figure 13: the critical HSLM-A train of each bridge,
    the one whose moving-load acceleration exceeds 5 m/s2 in the speed range."""
    json_path = tmp_path / "result.json"
    CliRunner().invoke(check, [str(ROOT / "examples" / folder / "bridge.toml"), "--no-pdf", "--json", str(json_path)])
    envelopes = json.loads(json_path.read_text())["envelopes"]
    peak = {}
    for row in envelopes:
        peak[row["train"]] = max(peak.get(row["train"], 0.0), row["deck_acceleration_max"])
    assert max(peak, key=peak.get) == critical
    assert peak[critical] > 5.0
