"""eurocheck.study.report: the study report's context from tidy tables, and its PDF."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from study_inputs import write_study

from eurocheck.study import dimensions, maps, report, spec

ROOT = Path(__file__).resolve().parent.parent

AXES = """
[[axes]]
key = "bridge.span"
values = ["15 m", "20 m"]
[[axes]]
key = "bridge.damping"
values = ["1 %", "2 %"]
[[axes]]
key = "rules.sets"
values = [["EN1990-A2"], ["D51-proposal"]]
"""
# the cases in the study's order (product, last axis fastest) and the status of their one check
CASES = [  # (span, damping, rule set, status)
    ("15 m", "1 %", "EN1990-A2", "FAIL"), ("15 m", "1 %", "D51-proposal", "PASS"),
    ("15 m", "2 %", "EN1990-A2", "PASS"), ("15 m", "2 %", "D51-proposal", "PASS"),
    ("20 m", "1 %", "EN1990-A2", "FAIL"), ("20 m", "1 %", "D51-proposal", "FAIL"),
    ("20 m", "2 %", "EN1990-A2", "PASS"), ("20 m", "2 %", "D51-proposal", "NOT EVALUATED"),
]  # fmt: skip
TRAINS = ["HSLM-A1", "HSLM-A2"]
SPEEDS = [300.0, 320.0, 340.0]


def _tables() -> tuple[pd.DataFrame, pd.DataFrame]:
    """A synthetic TTBI-like table: 8 cases x 2 trains x 3 speeds, the unloading roughly linear in
    the deck acceleration."""
    random = np.random.default_rng(7)
    rows, checks = [], []
    for case, (span, damping, rule_set, status) in enumerate(CASES):
        sets = f'["{rule_set}"]'
        for order, train in enumerate(TRAINS):
            head = {"case": case, "base": "bridge.toml", "bridge.span": span, "bridge.damping": damping, "rules.sets": sets, "train_order": order, "train": train}
            for speed in SPEEDS:
                acceleration = float(random.uniform(1.0, 8.0))
                rows.append({**head, "speed_kmh": speed, "deck_acceleration_max": acceleration, "deck_displacement_max": 1e-3 * acceleration, "wheel_unloading_max": 0.05 * acceleration + float(random.normal(0, 0.03))})
            rule = "EN1990-A2.deck-acceleration.ballastless" if rule_set == "EN1990-A2" else "D51.unloading"
            limit, unit = (5.0, "m/s^2") if rule_set == "EN1990-A2" else (0.6, "")
            checks.append({**head, "id": rule, "rule_set": rule_set, "value": 1.0, "limit": limit, "unit": unit, "utilisation": 0.5, "status": status})
    return pd.DataFrame(rows), pd.DataFrame(checks)


@pytest.fixture
def context(tmp_path):
    study = spec.read_study(write_study(tmp_path, AXES))
    rows, checks = _tables()
    return report.study_report_context(study, rows, checks), rows


def test_regression_line_and_r2_match_numpy(context):
    """Closed form: the least-squares line of numpy.polyfit and r² = Pearson's r squared."""
    found, rows = context
    unloading = next(c for c in found["criteria"] if c["y"].startswith("Max. wheel unloading"))
    x, y = rows["deck_acceleration_max"].to_numpy(), rows["wheel_unloading_max"].to_numpy()
    slope, intercept = np.polyfit(x, y, 1)
    assert unloading["points"] == 48
    assert unloading["fit"][0] == pytest.approx(slope, rel=1e-12)
    assert unloading["fit"][1] == pytest.approx(intercept, rel=1e-9, abs=1e-12)
    assert unloading["fit"][2] == pytest.approx(np.corrcoef(x, y)[0, 1] ** 2, rel=1e-9)
    assert 0.5 < unloading["fit"][2] < 1.0  # the noise is small against the trend
    assert not unloading["fallback"]


def test_pass_shares_per_rule_set(context):
    found, _ = context
    shares = {s["rule_set"]: s for s in found["rule_sets"]}
    assert shares["EN1990-A2"] == {"rule_set": "EN1990-A2", "cases": 4, "pass": 2, "fail": 2, "not_verified": 0, "share": "50.0 %"}
    assert (shares["D51-proposal"]["pass"], shares["D51-proposal"]["fail"], shares["D51-proposal"]["not_verified"]) == (2, 1, 1)
    assert found["counts"]["cases"] == 8 and (found["counts"]["pass"], found["counts"]["fail"], found["counts"]["not_verified"]) == (4, 3, 1)


def test_disagreements_are_the_groups_whose_verdicts_differ(context):
    found, _ = context
    # (15 m, 1 %): FAIL against PASS; (20 m, 2 %): PASS against NOT VERIFIED; the other two agree
    assert [d["cases"] for d in found["disagreements"]] == ["0, 1", "6, 7"]
    assert "bridge.span = 15 m" in found["disagreements"][0]["where"] and "bridge.damping = 1 %" in found["disagreements"][0]["where"]
    assert found["disagreements"][0]["verdicts"] == "EN1990-A2: FAIL; D51-proposal: PASS"
    assert found["several_rule_sets"]


def test_pass_fail_map_cells(context):
    found, _ = context
    overall, *per_set = found["maps"]
    assert (overall["x"], overall["y"], overall["columns"]) == ("bridge.span", "bridge.damping", ["15 m", "20 m"])
    cells = {(r["label"], col): cell for r in overall["rows"] for col, cell in zip(overall["columns"], r["cells"])}
    assert cells[("1 %", "15 m")] == {"text": "1 PASS, 1 FAIL", "class": "mixed", "cases": 2}
    assert cells[("2 %", "15 m")]["text"] == "PASS (2)" and cells[("2 %", "15 m")]["class"] == "pass"
    assert cells[("1 %", "20 m")]["text"] == "FAIL (2)"
    assert cells[("2 %", "20 m")]["text"] == "1 PASS, 1 NOT VERIFIED"
    by_title = {m["title"]: m for m in per_set}
    assert sorted(by_title) == ["D51-proposal", "EN1990-A2"]
    a2 = by_title["EN1990-A2"]["rows"]
    assert [c["text"] for c in a2[0]["cells"]] == ["FAIL", "FAIL"] and [c["text"] for c in a2[1]["cells"]] == ["PASS", "PASS"]
    assert by_title["D51-proposal"]["rows"][1]["cells"][1]["text"] == "NOT VERIFIED"


def test_envelopes_take_the_maximum_over_the_cases(context):
    found, rows = context
    deck = found["speed_figures"][0]
    curves, ylabel, limits = deck["figure"].args
    assert ylabel.startswith("Max. deck acceleration") and "span 15 m" in deck["caption"]
    # one figure per span; a curve per train and damping (4 curves), each over both rule sets' cases
    assert [c[0] for c in curves] == ["HSLM-A1, 1 %", "HSLM-A1, 2 %", "HSLM-A2, 1 %", "HSLM-A2, 2 %"]
    chosen = rows[(rows["train"] == "HSLM-A1") & (rows["bridge.span"] == "15 m") & (rows["bridge.damping"] == "1 %")]
    assert curves[0][1] == SPEEDS and curves[0][2] == pytest.approx(chosen.groupby("speed_kmh")["deck_acceleration_max"].max().tolist())
    assert [v for _, v in limits] == [5.0]
    span = found["axis_figures"][0]["figure"]
    assert span.args[1] == "bridge.span [m]" and span.args[0][0][1] == [15.0, 20.0]
    assert span.args[0][0][2] == pytest.approx(rows[rows["train"] == "HSLM-A1"].groupby("bridge.span")["deck_acceleration_max"].max().tolist())


def test_zipped_axes_that_follow_another_do_not_name_cases(tmp_path):
    zipped = '[study]\nname = "z"\nbases = ["bridge.toml"]\ncombine = "zip"\n[[axes]]\nkey = "bridge.span"\nvalues = ["10 m", "10 m", "20 m", "20 m"]\n[[axes]]\nkey = "bridge.mass_per_length"\nvalues = ["15 t/m", "15 t/m", "25 t/m", "25 t/m"]\n[[axes]]\nkey = "bridge.damping"\nvalues = ["1 %", "2 %", "1 %", "2 %"]\n'
    write_study(tmp_path, "")
    (tmp_path / "study.toml").write_text(zipped, encoding="utf-8")
    study = spec.read_study(tmp_path / "study.toml")
    rows = pd.DataFrame([{"case": c, "bridge.span": s, "bridge.mass_per_length": m, "bridge.damping": d} for c, (s, m, d) in enumerate([("10 m", "15 t/m", "1 %"), ("10 m", "15 t/m", "2 %"), ("20 m", "25 t/m", "1 %"), ("20 m", "25 t/m", "2 %")])])
    dims = dimensions.dimensions(study, rows, [0, 1, 2, 3])
    assert [d.key for d in dimensions.independent(dims)] == ["bridge.span", "bridge.damping"]  # the mass follows the span
    found = maps.pass_fail_maps(dims, {0: "PASS", 1: "FAIL", 2: "PASS", 3: "PASS"}, {})
    assert (found[0]["x"], found[0]["y"]) == ("bridge.span", "bridge.damping")  # span x mass is no grid


def test_split_number_reads_values_with_units():
    assert dimensions.split_number("15 m") == (15.0, "m") and dimensions.split_number(20) == (20.0, "")
    assert dimensions.split_number("1.5 %") == (1.5, "%") and dimensions.split_number("ballasted") is None
    assert dimensions.split_number(True) is None and dimensions.split_number('["EN1990-A2"]') is None


def test_the_study_pdf_renders(tmp_path):
    study = spec.read_study(write_study(tmp_path, AXES))
    rows, checks = _tables()
    assert report.study_pdf(study, rows, checks).startswith(b"%PDF")


REDUCED_D51 = """
[study]
name = "D5.1 population, reduced"
bases = ["{root}/examples/d51-slab-10m/bridge.toml", "{root}/examples/d51-slab-25m/bridge.toml"]
[[axes]]
key = "trains.use"
values = [["HSLM-A3"]]
[[axes]]
key = "analysis.speed_min"
values = ["370 km/h"]
[[axes]]
key = "rules.sets"
values = [["EN1990-A2", "D51-proposal"]]
"""


def test_a_reduced_d51_population_runs_through_the_engine_and_the_report(tmp_path):
    """examples/study-d51-population reduced to two bridges, HSLM-A3, 370-400 km/h, on a local
    cluster of one worker; the 25 m bridge exceeds 5 m/s² with HSLM-A3 near 390 km/h (D5.1
    section 4.2: its critical train; examples/d51-slab-25m/README.md: 6.23 m/s² at 390 km/h)."""
    from eurocheck.study import cases, engine, table, tasks
    from eurocheck.study.store import Store

    path = tmp_path / "study.toml"
    path.write_text(REDUCED_D51.format(root=ROOT.as_posix()), encoding="utf-8")
    study = spec.read_study(path)
    found = cases.generate(study)
    work = tasks.tasks(found)
    store = Store(tmp_path / "store")
    with engine.client_for(None, 1) as client:
        engine.run(client, work, store)
    rows, checks = table.tables(study, found, work, store)
    context = report.study_report_context(study, rows, checks)
    overall = context["maps"][0]
    assert (overall["x"], overall["columns"]) == ("span (from the base file)", ["10 m", "25 m"])
    peak_25 = rows.loc[rows["case"] == 1, "deck_acceleration_max"].max()
    assert 5.0 < peak_25 < 7.0
    assert overall["rows"][0]["cells"][1]["text"] == "FAIL"
    shares = {s["rule_set"]: s for s in context["rule_sets"]}
    assert shares["D51-proposal"]["not_verified"] == 2  # moving loads: no wheel unloading, no Nadal
    assert [c["y"] for c in context["criteria"]] == ["Max. deck displacement [mm]"]  # the moving-load fallback
    assert report.study_pdf(study, rows, checks).startswith(b"%PDF")


@pytest.mark.parametrize(("example", "count", "work"), [("study-d51-population/study.toml", 5, 50), ("study-d51-population/ttbi.toml", 10, 10), ("study-committee-spans/study.toml", 48, 480), ("study-d51-population/study-3d-high-quality.toml", 5, 50), ("study-d51-population/study-3d-alert-limit.toml", 5, 50)])
def test_the_example_studies_generate_valid_cases(example, count, work):
    """examples/study-*: every case passes the bridge.toml loader; the counts of their READMEs."""
    from eurocheck.study import cases, tasks

    found = cases.generate(spec.read_study(ROOT / "examples" / example))
    assert len(found) == count and len(tasks.tasks(found)) == work
