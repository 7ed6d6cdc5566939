"""examples/seed001-truss-3d: seed 001's 55 m through-truss under empty gondola cars, 3D TTBI.

Seed 001 (Zh. et al., "Mathematical Modeling of the Interaction of a Metal Bridge Superstructure
with Rolling Stock"): eq. 8, the loaded lateral period T_p = T_0 sqrt(1 + p/m) = 0.5 sqrt(1 +
1.8/6.1) = 0.57 s (1.76 Hz); section 2.8, the empty car's critical speed 94-97 km/h with new
wheels and 40 km/h with worn ones; section 2.7, Nadal's q0 = 1.34 for the worn 75 deg flange and
|k_d| <= 0.9. The crossing's values are this version's results (the example README compares them
with the seed's and explains the differences), kept as regression guards.
"""

import importlib.util
import json
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from eurocheck.cli import check
from eurocheck.ttbi import freight_wagon
from conftest import ROOT, SHARES_EXAMPLE_ANALYSES, sharing_example_analyses

FOLDER = ROOT / "examples" / "seed001-truss-3d"


def _script(name: str, file: str):
    """The example's script as a module (registered first: its dataclasses look their module up)."""
    spec = importlib.util.spec_from_file_location(name, FOLDER / file)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


hunting = _script("seed001_hunting", "hunting.py")


def test_modes_file_is_what_make_modes_writes():
    """The shipped truss_modes_3d.csv is make_modes.py's output (regenerate it, compare bytes)."""
    module = _script("seed001_make_modes", "make_modes.py")
    x = np.arange(0.0, module.L + 1e-9, 1.25)
    shipped = (FOLDER / "truss_modes_3d.csv").read_text().splitlines()
    data = [line for line in shipped if not line.startswith("#")]
    assert data[0].startswith("mode, frequency [Hz]") and data[1:] == module.rows(x)


def test_loaded_lateral_frequency_is_seed_001_eq_8():
    """Seed 001, eq. 8: T_p = T_0 sqrt(1 + p/m) = 0.5 sqrt(1 + 1.8/6.1) = 0.57 s, f = 1.76 Hz.
    The example's lateral mode (2.0 Hz = 1/T_0, sin(pi x/L) at both rails, modal mass m L/2) with the
    gondola train's 1.8 t/m carried by the rails: the closed form to 1e-6, the seed's 1.76 Hz within 0.2 %."""
    unloaded, loaded, closed = hunting.loaded_lateral_frequency()
    assert unloaded == pytest.approx(2.0, rel=1e-9)
    assert loaded == pytest.approx(closed, rel=1e-6)
    assert loaded == pytest.approx(1.76, rel=2e-3)
    assert 1.0 / loaded == pytest.approx(0.57, abs=0.005)


def test_example_car_is_the_catalogue_car_with_the_fitted_bogie_yaw_stiffness():
    """bridge.toml's [[ttbi.cars]] entry is eurocheck/ttbi/freight_wagon.py's car (seed 001 Table 1:
    2.42 Hz sway, 4.89 Hz bounce; eq. 8: 1.8 t/m) written out, plus only the secondary longitudinal
    stiffness (the fitted bogie yaw stiffness): the same mass and, without it, the same K and C within
    the TOML's rounding (1e-6)."""
    example, catalogue = hunting.example_car().matrices_3d(), freight_wagon.gondola_18_100(1).matrices_3d()
    assert example.mass == pytest.approx(catalogue.mass, rel=1e-6)
    assert example.C == pytest.approx(catalogue.C, rel=1e-6, abs=1e-3)
    extra = example.K - catalogue.K
    assert np.abs(extra).max() > 1e5  # the bogie yaw springs
    stages = [s for s in hunting.example_car().suspensions if s.stiffness_x not in (0.0, freight_wagon.AXLE_BOX_STIFFNESS)]
    assert len(stages) == 2 and all(s.stiffness_x * s.semi_spacing**2 == pytest.approx(0.71e6, rel=0.01) for s in stages)


def test_hunting_speeds_new_against_worn_wheel():
    """Seed 001, section 2.8: new wheels 94-97 km/h, worn 40 km/h. The example's car is fitted to the
    new wheel (its bogie yaw stiffness), so 94-97 km/h is met by construction; the worn wheel
    (equivalent conicity 0.208 against 0.053) lowers it to 68 km/h, not to the seed's 40 km/h (README).
    The catalogue car, without bogie yaw stiffness, hunts at 61-66 km/h whatever the wheel."""
    cases = {(h.vehicle, h.label): h for h in hunting.hunting_cases()}
    assert cases["example", "new"].conicity == pytest.approx(0.053, abs=0.002)
    assert cases["example", "worn"].conicity == pytest.approx(0.208, abs=0.002)
    assert 94.0 * 0.995 <= cases["example", "new"].speed_kmh <= 97.0
    assert cases["example", "worn"].speed_kmh == pytest.approx(68.4, rel=0.01)
    assert cases["catalogue", "new"].speed_kmh == pytest.approx(65.7, rel=0.01)
    assert cases["catalogue", "worn"].speed_kmh == pytest.approx(61.2, rel=0.01)
    assert cases["example", "worn"].frequency == pytest.approx(1.50, rel=0.02)
    assert all(h.dominant_body == "car 1" for h in cases.values())


def test_time_domain_onset_brackets_the_worn_critical_speed():
    """Two routes (issue 10): the worn car released in its least damped mode decays at 0.98 V_c and grows
    at 1.02 V_c of the eigenvalue route."""
    _, slower, faster = hunting.time_domain_check()
    assert slower < 0.0 < faster


@pytest.fixture(scope="module")
def crossing(tmp_path_factory):
    out = tmp_path_factory.mktemp("seed001")
    json_path = out / "result.json"
    with sharing_example_analyses():
        run = CliRunner().invoke(check, [str(FOLDER / "bridge.toml"), "--out", str(out), "--json", str(json_path), "--no-pdf"])
    assert run.exit_code == 1, run.output
    return json.loads(json_path.read_text())


# rule id: (status, value, governing speed [km/h])
VERDICTS = {
    "Freight-truss.nadal.q0": ("PASS", 0.4148, 120.0),
    "Freight-truss.unloading": ("PASS", 0.8388, 100.0),
    "EN14363.unloading": ("FAIL", 0.8388, 100.0),
    "EN14363.nadal": ("PASS", 0.4148, 120.0),
    "EN14363.guiding-force": ("PASS", 11.708, 100.0),
    "EN14363.instability": ("PASS", 6.2216, 110.0),
}


@SHARES_EXAMPLE_ANALYSES
def test_crossing_verdict_per_rule(crossing):
    """Seed 001's own criteria (section 2.7) pass over 40-120 km/h: Nadal 0.41 <= q0 = 1.337 (eq. 5 for
    delta 75 deg, mu 0.4; the seed's 1.34, eq. 7) and unloading 0.84 <= 0.9 (eq. 4), while EN 14363's
    unloading limit 0.6 fails from 80 km/h; the halved time step moves no governing maximum by more than 1 %."""
    assert crossing["verdict"] == "FAIL"
    by_id = {c["id"]: c for c in crossing["checks"]}
    assert set(by_id) == set(VERDICTS)
    for rule_id, (status, value, speed) in VERDICTS.items():
        assert by_id[rule_id]["status"] == status, rule_id
        assert by_id[rule_id]["value"] == pytest.approx(value, rel=0.02), rule_id
        assert by_id[rule_id]["governing"]["speed_kmh"] == pytest.approx(speed), rule_id
    assert by_id["Freight-truss.nadal.q0"]["limit"] == pytest.approx(1.337, abs=1e-3)
    assert crossing["ttbi"]["time_step_check"]["relative_change"] < 0.01


@SHARES_EXAMPLE_ANALYSES
def test_crossing_lateral_response_per_speed(crossing):
    """Per speed, 40-120 km/h (seed 001 section 2.6): the lateral deck acceleration at midspan peaks at
    80 km/h, where the worn car's kinematic hunting frequency V / 13.07 m meets the loaded lateral mode
    (1.76 Hz at 83 km/h, hunting.py); seed 001 finds the resonance at 90 km/h. The car hunts above its
    68 km/h (carbody lateral acceleration jumps from 0.66 to 1.62 m/s2 between 60 and 70 km/h) without
    striking its flanges (wheelset offset under the 6.8 mm flangeway clearance) and no wheel lifts off
    on the deck."""
    rows = {row["speed_kmh"]: row for row in crossing["envelopes"]}
    assert sorted(rows) == pytest.approx(np.arange(40.0, 121.0, 10.0))
    deck_y = {v: rows[v]["deck_acceleration_y_max"] for v in rows}
    assert max(deck_y, key=deck_y.get) == pytest.approx(80.0)
    expected = {60.0: (0.109, 0.657), 80.0: (0.360, 1.751), 90.0: (0.241, 1.342)}
    for v, (deck, carbody) in expected.items():
        assert deck_y[v] == pytest.approx(deck, rel=0.03)
        assert rows[v]["carbody_acceleration_y_max"] == pytest.approx(carbody, rel=0.03)
    for row in rows.values():
        assert row["wheelset_lateral_offset_max_m"] < 6.8e-3
        assert not row["flange_contact_on_deck"] and not row["lift_off"]
