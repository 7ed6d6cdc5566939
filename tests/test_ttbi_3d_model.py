"""The 3D crossing assembled from the product's pieces (eurocheck.ttbi.model3d) and reduced to its
running-safety maxima (eurocheck.ttbi.outcome3d), on the InBridge4EU D5.1 25 m slab bridge
(seed 002, Table 1; examples/d51-slab-25m-ttbi) crossed by HSLM-A3 in 3D (seed 002, Tables 6-10)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from eurocheck.bridges.build import build_bridge
from eurocheck.config.loader import load
from eurocheck.ttbi.irregularity import PROFILE_CLASSES
from eurocheck.ttbi.model3d import (
    WheelRailSpec,
    contact_tables,
    irregularity_grid,
    kernel_contact_tables,
    setup_3d,
    vertical_tread_constants,
    with_irregularities,
)
from eurocheck.ttbi.states3d import static_wheel_loads
from eurocheck.ttbi.outcome3d import crossing_maxima_3d
from eurocheck.ttbi.rail_irregularity import rail_profiles
from eurocheck.ttbi.simulate import crossing, hertz_constant
from eurocheck.wheel_rail.profiles import WheelsetTrack

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "d51-slab-25m-ttbi" / "bridge.toml"
APPROACH = 50.0  # [m]
#: Alert-limit speed: the catalogue HSLM-A3 in 3D hunts on S1002/60E1 1:40 above about 250 km/h
#: (wheelsets in flange contact, wheels lifting), see the report; 200 km/h rides on the treads.
ALERT_SPEED = 200 / 3.6  # [m/s]
SMOOTH_SPEED = 390 / 3.6  # [m/s]


@pytest.fixture(scope="module")
def case():
    case = load(EXAMPLE)
    return case, build_bridge(case, case.damping)[0].as_modal(), case.vehicles[0]


@pytest.fixture(scope="module")
def alert(case):
    """HSLM-A3 over one d51-alert-limit realisation (seed 1) on S1002/60E1 1:40, mu 0.3."""
    c, bridge, train = case
    profiles = rail_profiles(PROFILE_CLASSES["d51-alert-limit"], irregularity_grid(bridge, train, APPROACH), seed=1, n_waves=500)
    setup = setup_3d(train, bridge, WheelRailSpec(), profiles, c.output_points, APPROACH)
    return profiles, setup, *crossing_maxima_3d(setup, ALERT_SPEED)


def test_contact_tables_are_computed_once_per_pair_and_set_the_wheelset_geometry(case):
    """The tables are cached by the pair's geometry (mu and the Hertz option apply afterwards);
    the vehicle's wheelsets take the tables' b0 (half of back-to-back + 2 x 70 mm taping line,
    WheelsetTrack) and the catalogue's wheel radius; hertz="vertical": the centred wheelset's two
    wheels each carry half the vertical model's force C_H d^1.5 at the same approach d (Zhai, Wang
    & Lin 2004, simulate.hertz_constant), the tread angle and spin creep divided out."""
    c, bridge, train = case
    spec = WheelRailSpec()
    first = kernel_contact_tables(spec, 0.43)
    setup = setup_3d(train, bridge, WheelRailSpec(mu=0.4), None, c.output_points, APPROACH)
    assert kernel_contact_tables(spec, 0.43) is first
    assert setup.contact.mu == 0.4
    assert np.all(setup.vehicle.b0 == WheelsetTrack().b0) and np.all(setup.vehicle.r0 == 0.43)
    vertical = contact_tables(WheelRailSpec(hertz="vertical"), 0.43)
    assert np.array_equal(vertical.c_h[:, 1], setup.contact.c_h[:, 1])
    # static_wheel_loads has no creep: check the contact-angle part with the spin coefficient off
    spin_free = dataclasses.replace(vertical, k23=np.zeros_like(vertical.k23))
    spin_free = dataclasses.replace(spin_free, c_h=vertical_tread_constants(spin_free, 0.43))
    d = 1.2e-4  # [m] a static approach of both treads of the centred first wheelset
    u = np.zeros(setup.vehicle.mass.size)
    u[setup.vehicle.wheelset_dofs[0, 1]] = d
    Q = static_wheel_loads(setup.vehicle, spin_free, u)[:2]
    assert Q == pytest.approx(np.full(2, 0.5 * hertz_constant(0.43) * d**1.5), rel=1e-9)
    assert setup.wheelset_names[0] == "power car 1 bogie 1 wheelset 1" and len(setup.wheelset_names) == 46


def test_alert_limit_crossing_gives_finite_plausible_running_safety(alert):
    """D5.1 25 m slab, HSLM-A3, S1002/60E1 1:40, alert-limit realisation at 200 km/h: every
    maximum finite; unloading and Nadal in a plausible range (D5.1 Tables 11-12 report
    concomitant unloading 0.37 on this bridge at the alert limit over its 150-400 km/h sweep:
    between 0.02 and 0.6 here, the D5.1 proposal's limit); the Nadal quotient below 0.8 (EN 14363's
    limit) and above the bare contact angle's 0.02; the governing wheels on the bridge; the
    realisation's level and alignment sigma at D5.1's 1.25 / 0.85 mm (seed 002, section 3.3)."""
    _, setup, result, m = alert
    sigma = {s.component: s.measured for s in setup.sigmas}
    assert sigma["level"] == pytest.approx(1.25e-3, rel=1e-6) and sigma["alignment"] == pytest.approx(0.85e-3, rel=1e-6)
    for value in (m.deck_acceleration, m.deck_displacement, m.deck_lateral_acceleration, m.deck_lateral_displacement, m.wheel_Q_max, m.wheel_Y_max,
                  m.wheelset_lateral_max, m.carbody_acceleration, m.carbody_lateral_acceleration, m.wheel_unloading):  # fmt: skip
        assert np.all(np.isfinite(value))
    assert np.all([np.isfinite(g.value) for g in m.governing])
    assert 0.02 < m.safety.unloading.value < 0.6
    assert 0.02 < m.safety.nadal.value < 0.8
    assert m.wheel_unloading == pytest.approx(m.safety.unloading.value)
    assert np.max(m.deck_lateral_displacement) > 0.0 and m.carbody_lateral_acceleration > 0.0
    assert not m.lift_off
    for g in m.governing:
        assert 0.0 <= g.position <= setup.bridge.deck_length
        assert g.name == setup.wheelset_names[g.wheelset]
    nadal = m.governing_wheel("nadal")
    assert nadal.side in ("left", "right") and nadal.wheel == 2 * nadal.wheelset + ("left", "right").index(nadal.side)


def test_smooth_track_symmetric_vehicle_matches_the_vertical_plane_crossing(case):
    """Straight smooth track, the symmetric HSLM-A3 and the D5.1 bridge (lateral and torsion modes
    present): every lateral output is zero to round-off and the vertical maxima equal the
    vertical-plane crossing's (eurocheck.ttbi.simulate.crossing: the train in bounce and pitch only,
    through the same kernels since 6852a13) within 0.5 % at 390 km/h (issue 10, validation). Contact matched with hertz="vertical": each of the two treads carries half the
    vertical model's one-per-wheelset force at the same approach (model3d.vertical_tread_constants)."""
    c, bridge, train = case
    setup = with_irregularities(setup_3d(train, bridge, WheelRailSpec(hertz="vertical"), None, c.output_points, APPROACH), None)
    assert setup.irregularities is None and setup.sigmas == ()
    reference = crossing(bridge, train, SMOOTH_SPEED, setup.points, approach=APPROACH)
    result, m = crossing_maxima_3d(setup, SMOOTH_SPEED, time_step=reference.time_step)
    Q0 = result.static_Q.mean()
    assert np.abs(result.wheelset_offset).max() < 1e-12
    assert np.abs(result.deck_lateral).max() < 1e-15 and np.abs(result.deck_lateral_acceleration).max() < 1e-9
    assert np.abs(result.carbody_lateral).max() < 1e-9
    assert np.abs(result.Y[0::2] + result.Y[1::2]).max() < 1e-9 * Q0
    assert m.safety.guiding_force_sum.value < 1e-9 * Q0 and m.carbody_lateral_acceleration < 1e-9
    wheelset_forces = result.Q[0::2] + result.Q[1::2]
    for mine, theirs in (
        (m.deck_acceleration, np.abs(reference.deck_acceleration).max(axis=1)),
        (m.deck_displacement, np.abs(reference.deck_displacement).max(axis=1)),
        (wheelset_forces.max(axis=1), reference.wheel_forces.max(axis=1)),
        (wheelset_forces.min(axis=1), reference.wheel_forces.min(axis=1)),
        (np.abs(result.carbody_vertical).max(axis=1), np.abs(reference.carbody_acceleration).max(axis=1)),
    ):
        assert mine == pytest.approx(theirs, rel=5e-3)


def test_a_crossing_that_leaves_the_models_range_is_recorded_not_raised(alert):
    """HSLM-A3 (no yaw dampers) on S1002/60E1 1:40 over the alert-limit track at 390 km/h hunts until a
    wheelset leaves the contact table (the linearised train's critical speed is about 205-275 km/h,
    benchmarks/vehicle_critical_speed.py): the sweep's outcome says the crossing did not complete and
    carries no maxima, so its speed is a coverage gap rather than a PASS or a crash."""
    from eurocheck.ttbi.outcome3d import crossing_outcome_3d

    profiles, setup, *_ = alert
    outcome = crossing_outcome_3d(setup, SMOOTH_SPEED, profiles)
    assert outcome.unloaded.startswith("the 3D crossing did not complete") and outcome.maxima is None
    assert "contact table" in outcome.unloaded or "not a finite number" in outcome.unloaded
    assert outcome.result.time_step > 0.0
