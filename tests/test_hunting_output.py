"""The vehicle's linear critical speed as a product output (issue 10, item 6: "a critical-speed
search on straight track"): ttbi.critical_speed = true searches it for each 3D vehicle train with
the run's wheel-rail pair, and the JSON, the report and the notes carry it."""

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import MINIMAL
from test_vehicles_3d import CAR_3D_TOML, CAR_TOML

from eurocheck.config.loader import load
from eurocheck.errors import InputError
from eurocheck.ttbi import hunting
from eurocheck.ttbi.model3d import rail_profile, wheel_profile, wheel_radius
from eurocheck.wheel_rail import vehicle_stability
from eurocheck.wheel_rail.geometry import contact_table

# one 25 m car with the required 3D keys (tests/test_vehicles_3d.py), on a 1:20 cone (hunts in the range)
CAR = CAR_TOML + CAR_3D_TOML
CASE = (
    MINIMAL.replace('method = "moving_load"', 'method = "ttbi"').replace('use = ["HSLM-A1"]', "use = []")
    .replace('speed_min = "200 km/h"', 'speed_min = "240 km/h"').replace('speed_max = "300 km/h"', 'speed_max = "250 km/h"')
    + '[ttbi]\nmodel = "3d"\ncritical_speed = true\napproach = "20 m"\n[ttbi.wheel_rail]\nwheel = "conical"\nconicity = "1:20"\nrail = "60E1"\n'
    + CAR
)


def _search(case):
    vehicle, spec = case.vehicles[0], case.wheel_rail
    return hunting.hunting_speed(vehicle, wheel_profile(spec, wheel_radius(vehicle)), rail_profile(spec), spec.track, case.speed_max)


def test_the_boundary_found_is_where_the_least_damped_mode_turns_unstable(write_toml):
    """Two independent readings of the same linear model: just below the speed found every
    eigenvalue of the lateral state matrix has a negative real part, just above one is positive;
    the conicity is the contact table's equivalent conicity at 3 mm (a 1:20 cone on 60E1 1:40:
    close to the cone's 0.05)."""
    case = load(write_toml(CASE))
    found = _search(case)
    assert found.finding == "boundary"
    vehicle, spec = case.vehicles[0], case.wheel_rail
    table = contact_table(wheel_profile(spec, wheel_radius(vehicle)), rail_profile(spec), spec.track, np.linspace(-0.01, 0.01, 201))
    model = vehicle_stability.stability_model(vehicle, lambda W: vehicle_stability.table_contact(table, W, 3e-3))
    real_parts = lambda v: np.linalg.eigvals(vehicle_stability.state_matrix(model, v)).real.max()  # noqa: E731
    assert real_parts(0.995 * found.speed) < 0.0 < real_parts(1.005 * found.speed)
    assert found.conicity == pytest.approx(table.equivalent_conicity(3e-3), rel=1e-12)
    assert 0.04 < found.conicity < 0.06
    assert found.searched == pytest.approx((0.25 * case.speed_max, 1.5 * case.speed_max))


def test_a_stable_search_says_so(write_toml):
    """A 1:40 cone keeps the same car stable up to 1.5 x 250 km/h: no speed, finding 'stable'."""
    case = load(write_toml(CASE.replace('conicity = "1:20"', 'conicity = "1:40"')))
    found = _search(case)
    if found.finding == "boundary":  # then it must lie above the searched range's top
        pytest.fail(f"a boundary at {3.6 * found.speed:.0f} km/h inside the search")
    assert found.finding == "stable" and found.speed is None


def test_only_with_the_3d_model_and_recorded(write_toml):
    """With the vertical model the key is refused, naming it; in 3D its value is recorded."""
    vertical = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\ncritical_speed = true\n'
    with pytest.raises(InputError) as info:
        load(write_toml(vertical))
    assert [p.key for p in info.value.problems] == ["ttbi.critical_speed"]
    case = load(write_toml(CASE.replace("critical_speed = true\n", "")))
    setting = next(s for s in case.settings if s.key == "ttbi.critical_speed")
    assert setting.text == "false" and setting.origin == "default" and "not searched" in setting.note


def test_json_report_and_note_carry_it(write_toml, tmp_path):
    """Through the command line, at 340-350 km/h: the JSON names the speed, the frequency and the
    conicity; the car hunts from about 358 km/h, below 1.1 x 350 km/h, so a note says the lateral
    results show the vehicle's own hunting."""
    path = write_toml(CASE.replace('speed_min = "240 km/h"', 'speed_min = "340 km/h"').replace('speed_max = "250 km/h"', 'speed_max = "350 km/h"').replace('max_speed = "250 km/h"', 'max_speed = "290 km/h"'))
    out = tmp_path / "r.json"
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf", "--json", str(out)], capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    document = json.loads(out.read_text())
    (record,) = document["ttbi"]["vehicle_critical_speeds"]
    expected = _search(load(path))
    assert record["finding"] == "boundary" and record["critical_speed_kmh"] == pytest.approx(3.6 * expected.speed, rel=1e-12)
    assert record["equivalent_conicity"] == pytest.approx(expected.conicity, rel=1e-12)
    assert 350 < record["critical_speed_kmh"] < 1.1 * 350
    assert any("linear critical speed on straight track" in n and "own hunting" in n for n in document["notes"])


def test_the_report_states_it(write_toml):
    """The report's running-safety section carries one sentence per vehicle train."""
    from eurocheck import analysis
    from eurocheck.checks import selection
    from eurocheck.checks.evaluate import evaluate
    from eurocheck.report import context as report_context
    from eurocheck.report.render import render_html

    case = load(write_toml(CASE))
    result = analysis.run(case)
    context = report_context.build(result, evaluate(selection.select(case), result), selection.select(case))
    (sentence,) = context["ttbi"]["hunting"]
    assert sentence.startswith(f"3D cars: {report_context.kmh(result.vehicle_critical_speeds[0].speed)}, hunting at")
    assert "Linear critical speed (hunting) of the vehicle models" in render_html(context)


def test_a_pair_that_cannot_be_linearised_is_not_evaluated_and_said(write_toml):
    """A 0.5 cone on 60E1 inclined 1:20: the centred contact lies on the rail's gauge corner and its
    ellipse outside Kalker's table (a/b = 10.25, above 10), so the linear model's creep coefficients
    do not exist there; the search is "not evaluated", with the reason, and the note says so (it was
    an exception out of the analysis)."""
    case = load(write_toml(CASE.replace('conicity = "1:20"', 'conicity = 0.5\nrail_inclination = "1:20"')))
    found = _search(case)
    assert found.finding == "not evaluated" and found.speed is None
    assert "cannot be linearised" in found.reason and "a/b = 10.25" in found.reason
    assert "was not searched" in hunting.hunting_note(found, case.speed_max)


def test_only_the_centred_contact_is_linearised(write_toml):
    """A 0.3 cone on 60E1 inclined 1:20: the centred contact is an ordinary ellipse, but 6.9-10 mm
    out, on the flange, the contact is conformal or its ellipse outside Kalker's table. The linear
    model reads the centred contact alone (vehicle_stability.table_contact), so the search finds a
    boundary; until the Kalker constants were computed at the centre only, every shift of the table
    was, and this pair was wrongly "not evaluated"."""
    case = load(write_toml(CASE.replace('conicity = "1:20"', 'conicity = 0.3\nrail_inclination = "1:20"')))
    found = _search(case)
    assert found.finding == "boundary" and found.reason == ""
    assert 0.3 < found.conicity < 0.4
