"""Steady curving in the 3D model (issue 10, validation): a constant curve with cant over the whole
model, in the track-following frame (eurocheck.ttbi.crossing3d.Curve, states3d.curve_loads,
steady_curving_state; the kernel's curve creepages), and its inputs [ttbi] curve_radius,
curve_direction, cant.

Vehicle: the HSLM-A1 power car of the catalogue (InBridge4EU D5.1, seed 002, Tables 6-10: carbody
54.32 t, bogies 3.5 t, wheelsets 2 t; 3D geometry HSLM_3D [assumed there]) as one conventional
car with the HSLM-A power car's axle spacing (3 + 11 + 3 m, EN 1991-2 Annex E), on S1002 / 60E1
1:40 with mu 0.3, rigid straight-on-a-curve track (no bridge, no irregularity).

Closed forms (s = 2 b0 the rail-centre distance, phi_t = asin(cant / s) the track plane's roll,
m_b and h_b each body's mass and centre-of-gravity height above the rail, m = sum m_b the whole
vehicle; quasi-static curving, e.g. Iwnicki (ed., 2006), Handbook of Railway Vehicle Dynamics,
ch. 8 [verify chapter]):
  unbalanced lateral acceleration in the track plane  a_u = (v^2 / R) cos phi_t - g sin phi_t
  sum of the wheels' lateral forces on the rails      sum Y = -m a_u   (towards the outside for a_u > 0)
    (the issue's small-angle form m (v^2 / R - g h / s) takes cos phi_t = 1: 0.2 % apart at
    80 km/h, 0.4 % at 190 km/h here)
  load transfer (outer minus inner rail)              sum (Q_out - Q_in) = 2 a_u sum m_b h_b / s
"""

import dataclasses
import math
import json
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse

from conftest import MINIMAL
from eurocheck.config.loader import load
from eurocheck.errors import InputError
from eurocheck.ttbi.crossing3d import Bridge3D, Curve, RailIrregularities, Vehicle3D, conical_contact, crossing3d
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.states3d import _continued_curving_state, curve_loads, curving_start, static_state_3d, steady_curving_state
from eurocheck.ttbi.model3d import WheelRailSpec, contact_tables, curve_of, kernel_contact_tables, vehicle_3d
from eurocheck.ttbi.simulate import WHEEL_RADIUS, hertz_constant
from eurocheck.ttbi.vehicles import (
    G,
    HSLM_3D,
    HSLM_BOGIE_MASS,
    HSLM_POWER_CAR_BOGIE_INERTIA,
    HSLM_SUSPENSIONS,
    HSLM_VEHICLES,
    HSLM_WHEELSET_MASS,
    conventional_cars,
)

CANT = 0.100  # [m]


def no_bridge() -> Bridge3D:
    """A one-mode bridge far from the vehicle: the wheels stay on rigid ground."""
    return Bridge3D(np.array([30.0]), np.array([0.01]), np.array([1e4, 1e4 + 1.0]), np.zeros((4, 1, 4, 1)), 1.0, True)


@pytest.fixture(scope="module")
def power_car():
    """The HSLM-A1 power car (module docstring), its 3D vehicle, S1002/60E1 tables and b0."""
    m_p, I_p = HSLM_VEHICLES["HSLM-A1"][2]
    k_p, c_p, k_s, c_s = HSLM_SUSPENSIONS["HSLM-A1"]
    car = conventional_cars("HSLM-A1 power car", 1, m_p, I_p, 11.0, HSLM_BOGIE_MASS, HSLM_POWER_CAR_BOGIE_INERTIA, 3.0, HSLM_WHEELSET_MASS,
                            k_p, c_p, k_s, c_s, 20.0, "catalogue HSLM-A1 power car", HSLM_3D)  # fmt: skip
    spec = WheelRailSpec()
    b0 = kernel_contact_tables(spec, 0.43).b0
    return car, vehicle_3d(car, b0, 0.43), contact_tables(spec, 0.43), b0


def unbalanced(radius: float, speed: float, b0: float) -> float:
    """a_u [m/s2] in the track plane (module docstring), positive for a cant deficiency."""
    phi = math.asin(CANT / (2 * b0))
    return speed**2 / abs(radius) * math.cos(phi) - G * math.sin(phi)


def steady_tail(vehicle, contact, radius, speed, duration=0.5, initial_state=None):
    result = crossing3d(no_bridge(), vehicle, contact, speed, [0.5], approach=10.0, duration=duration, curve=Curve(radius, CANT), initial_state=initial_state)
    return result, result.time > result.time[-1] - 0.25


@pytest.mark.parametrize(
    "radius, kmh",
    [(2000.0, 80.0), (2000.0, 190.0), (1200.0, 160.0)],
    ids=["cant excess 62 mm", "cant deficiency 112 mm", "deficiency 151 mm, leading wheels on the flange"],
)
def test_wheel_forces_balance_the_unbalanced_centrifugal_force(power_car, radius, kmh):
    """Curve to the right (left rail outer), cant 100 mm: the sum of the eight wheels' lateral
    forces Y (in the track plane) equals -m a_u within 1 % (closed form, module docstring; m the
    whole car, 69.32 t), and within 1 % of the issue's small-angle m (v^2/R - g h/s) at these
    speeds; the outer-minus-inner vertical loads equal 2 a_u sum m_b h_b / s within 1.5 % (the
    statics of the cant deficiency with every body's centre-of-gravity height: carbody 1.712 m,
    bogies 0.5 m, wheelsets 0.43 m). The run holds the steady state (every Y steady to 1e-6 of the
    weight): steady_curving_state is an equilibrium of the time-domain kernel."""
    car, vehicle, contact, b0 = power_car
    speed = kmh / 3.6
    result, tail = steady_tail(vehicle, contact, radius, speed)
    mass = sum(b.mass for b in car.bodies)
    a_u = unbalanced(radius, speed, b0)
    sum_Y = result.Y[:, tail].sum(axis=0)
    assert np.ptp(result.Y[:, tail], axis=1).max() < 1e-6 * mass * G
    assert sum_Y.mean() == pytest.approx(-mass * a_u, rel=0.01)
    assert sum_Y.mean() == pytest.approx(-mass * (speed**2 / radius - G * CANT / (2 * b0)), rel=0.01)
    transfer = (result.Q[0::2] - result.Q[1::2])[:, tail].sum(axis=0).mean()  # left (outer) minus right (inner)
    assert transfer == pytest.approx(2 * a_u * sum(b.mass * b.cg_height for b in car.bodies) / (2 * b0), rel=0.015)
    assert np.sign(transfer) == np.sign(a_u)
    if radius < 1500.0:  # the leading wheelset of each bogie runs on its outer flange
        assert result.flange_steps[0] > 0 and result.flange_steps[4] > 0 and not result.flange_steps[1::2].any()


def test_sharp_curve_runs_on_both_flanges_and_still_balances(power_car):
    """200 m, cant 100 mm, 60 km/h (cant deficiency 112 mm): the steady state is found (by
    continuation from straight track where Newton from centred wheelsets fails) with the leading
    wheelsets on their outer flanges and the front bogie's trailing wheelset on its inner one (the
    stiff HSLM primary yaw, 12.5 MN/m per stage); sum Y = -m a_u within 1 %, the load transfer
    2 a_u sum m_b h_b / s within 1.5 % (0.6 % apart: the flange's rolling radius r_k - r0)."""
    car, vehicle, contact, b0 = power_car
    speed = 60 / 3.6
    result, tail = steady_tail(vehicle, contact, 200.0, speed, duration=0.3)
    mass = sum(b.mass for b in car.bodies)
    a_u = unbalanced(200.0, speed, b0)
    assert result.Y[:, tail].sum(axis=0).mean() == pytest.approx(-mass * a_u, rel=0.01)
    transfer = (result.Q[0::2] - result.Q[1::2])[:, tail].sum(axis=0).mean()
    assert transfer == pytest.approx(2 * a_u * sum(b.mass * b.cg_height for b in car.bodies) / (2 * b0), rel=0.015)
    assert np.flatnonzero(result.flange_steps).tolist() == [0, 3, 4]  # wheels: 1 left, 2 right, 3 left
    assert result.wheelset_offset[1, -1] > 4e-3 and result.wheelset_offset[0, -1] < -6e-3


def test_flange_running_beyond_the_continuations_reach_is_found_by_settling_in_time(power_car):
    """The 1:40 cone with its 70 deg flange (examples/d51-slab-25m-3d's pair) on a 7000 m curve with
    160 mm cant at 390 km/h (cant deficiency 96 mm): every wheelset runs on its outer flange, and
    the continuation from straight track stalls near the end (Newton finds no descent among the
    flanges' steep contact forces). curving_start settles in time from there and Newton polishes
    the state: sum Y = -m a_u within 1 % (the statics of the cant deficiency, module docstring),
    and the crossing started from it holds it (every Y steady to 1e-6 of the weight)."""
    car = power_car[0]
    spec = WheelRailSpec(wheel="conical")
    b0 = kernel_contact_tables(spec, 0.43).b0
    vehicle, contact = vehicle_3d(car, b0, 0.43), contact_tables(spec, 0.43)
    speed, curve = 390 / 3.6, Curve(7000.0, 0.16)
    loads = curve_loads(vehicle, curve, speed)
    with pytest.raises(TTBI3DError, match="stalled"):
        _continued_curving_state(vehicle, contact, loads, curve.curvature)
    start = curving_start(vehicle, contact, loads, curve, speed)
    assert np.all(start[vehicle.wheelset_dofs[:, 0]] < -6.9e-3)  # on the left (outer) flanges: 7.0 mm clearance
    result = crossing3d(no_bridge(), vehicle, contact, speed, [0.5], approach=10.0, duration=0.3, curve=curve)
    tail = result.time > 0.1
    mass = sum(b.mass for b in car.bodies)
    phi = math.asin(curve.cant / (2 * b0))
    a_u = speed**2 / curve.radius * math.cos(phi) - G * math.sin(phi)
    assert np.ptp(result.Y[:, tail], axis=1).max() < 1e-6 * mass * G
    assert result.Y[:, tail].sum(axis=0).mean() == pytest.approx(-mass * a_u, rel=0.01)


def test_time_domain_run_from_centred_wheelsets_settles_on_the_steady_state(power_car):
    """Two routes to steady curving at 2000 m / 190 km/h: Newton on the static equations
    (steady_curving_state) and the time-domain kernel from the wheelsets centred (the static state
    under the curve's loads), 8 s later: the wheelsets' offsets agree within 0.05 mm (they lie
    0.5 to 3.7 mm outwards), the sum of Y within 1 %."""
    car, vehicle, contact, b0 = power_car
    speed = 190 / 3.6
    curve = Curve(2000.0, CANT)
    loads = curve_loads(vehicle, curve, speed)
    centred = static_state_3d(dataclasses.replace(vehicle, gravity=loads), contact)
    steady = steady_curving_state(vehicle, contact, loads, curve.curvature, centred)
    result, tail = steady_tail(vehicle, contact, 2000.0, speed, duration=8.0, initial_state=(centred, np.zeros_like(centred)))
    y_steady = steady[vehicle.wheelset_dofs[:, 0]]
    assert np.all(y_steady < -4e-4) and np.all(y_steady > -4e-3)
    assert result.wheelset_offset[:, -1] == pytest.approx(y_steady, abs=5e-5)
    mass = sum(b.mass for b in car.bodies)
    assert result.Y[:, tail].sum(axis=0).mean() == pytest.approx(-mass * unbalanced(2000.0, speed, b0), rel=0.01)


def test_carbody_sits_inside_its_bogies_by_the_versine(power_car):
    """At the balance speed (a_u = 0: no lateral load on the secondary suspension) on 2000 m the
    carbody's centre lies l^2 / (2 R) inside the mean of its two bogies' centres, each body in its
    own track-following frame (the versine of a chord 2 l = 11 m: 7.56 mm), within 2 % (the rest:
    the bodies' small rolls at the springs' heights). Checks the suspension's curve pre-strain
    (vehicles_3d.curve_strains)."""
    car, vehicle, contact, b0 = power_car
    radius = 2000.0
    speed = math.sqrt(G * radius * math.tan(math.asin(CANT / (2 * b0))))
    curve = Curve(radius, CANT)
    loads = curve_loads(vehicle, curve, speed)
    u = steady_curving_state(vehicle, contact, loads, curve.curvature, static_state_3d(dataclasses.replace(vehicle, gravity=loads), contact))
    names = [b.name for b in car.bodies]
    sway = vehicle.body_dofs[:, 0]
    bogies = 0.5 * (u[sway[names.index("car 1 bogie 1")]] + u[sway[names.index("car 1 bogie 2")]])
    assert u[sway[names.index("car 1")]] - bogies == pytest.approx(5.5**2 / (2 * radius), rel=0.02)


def test_suspended_wheelset_runs_on_the_pure_rolling_line():
    """A coned wheelset (lambda = 0.1, no flange) on a yaw spring to a frame following the curve,
    free laterally, on an 800 m curve at 20 m/s with the cant that balances it (tan phi_t = v^2 /
    (g R)): it settles where its two wheels roll without longitudinal creep, the pure rolling line
    y = -r0 b0 / (lambda R) (outwards; Wickens; Iwnicki (ed., 2006), Handbook of Railway Vehicle
    Dynamics, ch. 8 [verify chapter]) within 1 %, from the centred start by the time-domain kernel
    and by steady_curving_state. Checks the kinematic creepage term -s / R."""
    conicity, radius, speed, r0, b0 = 0.1, 800.0, 20.0, 0.46, 0.75
    k_creep = 5e6 / 50e3 ** (2 / 3)  # f11 = f22 = 5 MN at 50 kN [assumed], as tests/test_ttbi_3d_kernel.py
    contact = conical_contact(conicity, r0, hertz_constant(WHEEL_RADIUS), k_creep, k_creep, mu=0.3)
    weight = 100e3  # [N]
    mass = np.array([weight / G, weight / G, 800.0, 700.0])
    K, C = np.diag([0.0, 0.0, 0.0, 3e6]), np.diag([3e5, 2e4, 1e4, 0.0])
    vehicle = Vehicle3D(mass, scipy.sparse.csr_matrix(K), scipy.sparse.csr_matrix(C), np.array([0.0, weight, 0.0, 0.0]), np.zeros(1),
                        np.array([[0, 1, 2, 3]]), np.array([b0]), np.array([r0]), body_dofs=np.array([[0, 1]]), curve_force=np.zeros(4))  # fmt: skip
    cant = 2 * b0 * math.sin(math.atan(speed**2 / (G * radius)))
    curve = Curve(radius, cant)
    loads = curve_loads(vehicle, curve, speed)
    centred = static_state_3d(dataclasses.replace(vehicle, gravity=loads), contact)
    expected = -r0 * b0 / (conicity * radius)
    assert steady_curving_state(vehicle, contact, loads, curve.curvature, centred)[0] == pytest.approx(expected, rel=0.01)
    result = crossing3d(no_bridge(), vehicle, contact, speed, [], approach=500.0, duration=8.0, curve=curve, initial_state=(centred, np.zeros(4)))
    assert result.wheelset_offset[0, -1] == pytest.approx(expected, rel=0.01)
    assert abs(loads[0]) < 1e-9 * weight  # balanced: no lateral load


def test_left_curve_mirrors_the_right_one(power_car):
    """A curve to the left (negative radius: the right rail outer) gives the right curve's forces
    mirrored: Q of the left and right wheels swapped, Y swapped and negated (symmetric car and profiles)."""
    _, vehicle, contact, _ = power_car
    right, _ = steady_tail(vehicle, contact, 2000.0, 190 / 3.6, duration=0.1)
    left, _ = steady_tail(vehicle, contact, -2000.0, 190 / 3.6, duration=0.1)
    swap = np.arange(right.Q.shape[0]).reshape(-1, 2)[:, ::-1].ravel()
    scale = np.abs(right.Q).max()
    assert np.abs(left.Q - right.Q[swap]).max() < 1e-9 * scale
    assert np.abs(left.Y + right.Y[swap]).max() < 1e-9 * scale
    assert left.wheelset_offset == pytest.approx(-right.wheelset_offset, abs=1e-12)


def test_infinite_radius_is_the_straight_track_bit_for_bit(power_car):
    """Curve(inf) adds exact zeros: the crossing over irregular rails equals the straight one's
    in every output, bit for bit (the straight path is untouched by the curve terms)."""
    _, vehicle, contact, _ = power_car
    x = np.arange(-20.0, 60.0, 0.25)
    rails = [1e-3 * np.sin(2 * np.pi * x / wavelength) * np.clip((x + 10.0) / 10.0, 0.0, 1.0) for wavelength in (17.0, 23.0, 31.0, 13.0)]
    irregularities = RailIrregularities(-20.0, 0.25, *rails)
    runs = [crossing3d(no_bridge(), vehicle, contact, 50.0, [0.5], irregularities, approach=10.0, duration=0.3, curve=c) for c in (None, Curve(math.inf, 0.0))]
    for name in ("Q", "Y", "wheelset_offset", "carbody_vertical", "carbody_lateral", "final_state"):
        assert np.array_equal(getattr(runs[0], name), getattr(runs[1], name)), name
    assert np.abs(runs[0].wheelset_offset).max() > 1e-5  # the rails did steer the wheelsets


def test_cant_beyond_the_rails_and_bodies_without_sway_are_refused(power_car):
    _, vehicle, _, b0 = power_car
    with pytest.raises(TTBI3DError, match="rail-centre distance"):
        curve_loads(vehicle, Curve(1000.0, 2 * b0), 50.0)
    rigid_sway = dataclasses.replace(vehicle, body_dofs=np.array([[-1, vehicle.body_dofs[0, 1]]]))
    with pytest.raises(TTBI3DError, match="free to sway"):
        curve_loads(rigid_sway, Curve(1000.0, 0.1), 50.0)
    with pytest.raises(TTBI3DError, match="body_dofs"):
        curve_loads(dataclasses.replace(vehicle, body_dofs=None), Curve(1000.0, 0.1), 50.0)


# --- inputs --------------------------------------------------------------------------------------

TTBI_3D = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\nmodel = "3d"\n'


def _problems(write_toml, text):
    with pytest.raises(InputError) as info:
        load(write_toml(text))
    return info.value.problems


@pytest.mark.parametrize(
    "text, key, expected, found",
    [
        (TTBI_3D + 'cant = "100 mm"\n', "ttbi.cant", "only with a curve: ttbi.curve_radius", "cant without a curve"),
        (TTBI_3D + 'curve_direction = "left"\n', "ttbi.curve_direction", "only with a curve: ttbi.curve_radius", "without a curve"),
        (TTBI_3D + 'curve_radius = "0 m"\n', "ttbi.curve_radius", "between 100 m and 1000 km", "'0 m'"),
        (TTBI_3D + 'curve_radius = "straight"\ncant = "100 mm"\n', "ttbi.cant", "only with a curve", "cant without a curve"),
        (TTBI_3D + 'curve_radius = "level"\n', "ttbi.curve_radius", 'or "straight"', "'level'"),
        (TTBI_3D + 'curve_radius = "-800 m"\n', "ttbi.curve_radius", "between 100 m and 1000 km", "'-800 m'"),
        (TTBI_3D + 'curve_radius = "800 m"\ncant = "2 m"\n', "ttbi.cant", "between 0 mm and 300 mm", "'2 m'"),
        (TTBI_3D + 'curve_radius = "800 m"\ncant = "100"\n', "ttbi.cant", "a length", "'100'"),
        (TTBI_3D.replace('"3d"', '"vertical"') + 'curve_radius = "800 m"\n', "ttbi.curve_radius", "no lateral freedom", "with model = 'vertical'"),
    ],
)
def test_curve_input_problems_name_the_key(write_toml, text, key, expected, found):
    problems = _problems(write_toml, text)
    assert [p.key for p in problems] == [key]
    assert expected in problems[0].expected and found in problems[0].found


def test_curve_refused_with_the_vertical_model_exits_2_without_traceback(write_toml):
    path = write_toml(MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + '[ttbi]\ncurve_radius = "3000 m"\ncant = "100 mm"\n')
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(path), "--no-pdf"], capture_output=True, text=True)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "ttbi.curve_radius" in run.stderr and "no lateral freedom" in " ".join(run.stderr.split())


def test_curve_is_recorded_and_reaches_the_setup(write_toml):
    """Given values are recorded as input, the direction and a missing cant as defaults (the
    outer rail named); straight track is the recorded default of model = '3d'; curve_of signs the
    radius by the direction."""
    case = load(write_toml(TTBI_3D + 'curve_radius = "3000 m"\ncant = "100 mm"\n'))
    settings = {s.key: s for s in case.settings}
    assert (settings["ttbi.curve_radius"].text, settings["ttbi.curve_radius"].origin) == ("3000 m", "input")
    assert (settings["ttbi.cant"].text, settings["ttbi.cant"].origin) == ("100 mm", "input")
    assert settings["ttbi.curve_direction"].origin == "default" and "left rail is the outer" in settings["ttbi.curve_direction"].note
    assert curve_of(case.ttbi) == Curve(3000.0, 0.1)
    left = load(write_toml(TTBI_3D + 'curve_radius = "800 m"\ncurve_direction = "left"\n'))
    notes = {s.key: s for s in left.settings}
    assert notes["ttbi.cant"].origin == "default" and notes["ttbi.cant"].text == "0 mm"
    assert curve_of(left.ttbi) == Curve(-800.0, 0.0)
    straight = load(write_toml(TTBI_3D))
    assert {s.key: s for s in straight.settings}["ttbi.curve_radius"].text == "straight" and curve_of(straight.ttbi) is None


def _on_curved_line(text, line):
    return text.replace("[line]", "[line]\n" + line)


def test_the_3d_model_runs_the_lines_curve_and_says_so(write_toml):
    """Without ttbi.curve_radius the 3D TTBI runs line.radius with line.cant (recorded as defaults
    that name the line); ttbi.cant and curve_direction apply to the line's curve; ttbi.curve_radius
    replaces it and says so, "straight" runs none; the vertical model records that it runs
    straight."""
    case = load(write_toml(_on_curved_line(TTBI_3D, 'radius = "1200 m"\ncant = "120 mm"')))
    settings = {s.key: s for s in case.settings}
    assert curve_of(case.ttbi) == Curve(1200.0, 0.12)
    assert (settings["ttbi.curve_radius"].text, settings["ttbi.curve_radius"].origin) == ("1200 m", "default")
    assert "line.radius" in settings["ttbi.curve_radius"].note and "line.cant" in settings["ttbi.cant"].note
    own_cant = load(write_toml(_on_curved_line(TTBI_3D + 'cant = "60 mm"\ncurve_direction = "left"\n', 'radius = "1200 m"\ncant = "120 mm"')))
    assert curve_of(own_cant.ttbi) == Curve(-1200.0, 0.06)
    assert {s.key: s for s in own_cant.settings}["ttbi.cant"].origin == "input"
    no_cant = load(write_toml(_on_curved_line(TTBI_3D, 'radius = "1200 m"')))
    assert curve_of(no_cant.ttbi) == Curve(1200.0, 0.0) and "no cant" in {s.key: s for s in no_cant.settings}["ttbi.cant"].note
    own = load(write_toml(_on_curved_line(TTBI_3D + 'curve_radius = "3000 m"\n', 'radius = "1200 m"\ncant = "120 mm"')))
    assert curve_of(own.ttbi) == Curve(3000.0, 0.0)
    assert "replaces line.radius 1200 m" in {s.key: s for s in own.settings}["ttbi.curve_radius"].note
    straight = load(write_toml(_on_curved_line(TTBI_3D + 'curve_radius = "straight"\n', 'radius = "1200 m"\ncant = "120 mm"')))
    note = {s.key: s for s in straight.settings}["ttbi.curve_radius"]
    assert curve_of(straight.ttbi) is None and (note.text, note.origin) == ("straight", "input") and "not run" in note.note
    vertical = load(write_toml(_on_curved_line(TTBI_3D.replace('"3d"', '"vertical"'), 'radius = "1200 m"')))
    note = {s.key: s for s in vertical.settings}["ttbi.curve_radius"]
    assert note.text == "straight" and "not applied" in note.note and curve_of(vertical.ttbi) is None


def test_a_line_curve_too_sharp_for_the_3d_model_names_the_key(write_toml):
    problems = _problems(write_toml, _on_curved_line(TTBI_3D, 'radius = "60 m"'))
    assert [p.key for p in problems] == ["line.radius"]
    assert "at least 100 m" in problems[0].expected and "60 m" in problems[0].found


def test_a_run_whose_every_crossing_fails_still_writes_its_report(write_toml, tmp_path):
    """A curve with no steady curving state (100 m at 200 km/h without cant: 31 m/s² unbalanced)
    fails every crossing before it starts (the continuation stalls, and settling in time from there
    diverges; the note says both): the PDF is still written (its figures of the governing crossings
    absent, not a template error), and the running-safety checks are NOT EVALUATED."""
    text = TTBI_3D.replace('speed_max = "300 km/h"', 'speed_max = "200 km/h"') + 'curve_radius = "100 m"\n[rules]\nsets = ["EN1990-A2", "EN14363"]\n'
    run = subprocess.run([sys.executable, "-m", "eurocheck", str(write_toml(text)), "--out", str(tmp_path / "reports"), "--json", str(tmp_path / "r.json")], capture_output=True, text=True)
    assert run.returncode == 1 and "Traceback" not in run.stderr and "internal error" not in run.stderr, run.stderr
    said = " ".join((run.stdout + run.stderr).split())
    assert "no steady curving state" in said and "stalled at" in said and "settling in time from there failed" in said
    assert (tmp_path / "reports" / "bridge-report.pdf").read_bytes()[:5] == b"%PDF-"
    checks = json.loads((tmp_path / "r.json").read_text())["checks"]
    safety = [c for c in checks if "Nadal" in c["title"] or "unloading" in c["title"]]
    assert safety and {c["status"] for c in safety} == {"NOT EVALUATED"}, [(c["id"], c["status"]) for c in checks]


def test_a_train_that_never_loaded_the_deck_has_no_dynamic_figures(write_toml):
    """Where every crossing of a train failed (the curve of the test above), its sweep holds zeros,
    not responses: phi'_dyn, the design factor and the peak deck responses are not computed (NaN,
    null in the JSON, "not computed" in the report and the comparison), never phi'_dyn = -1 or a
    peak deck acceleration of 0 m/s²."""
    from eurocheck import analysis
    from eurocheck.checks import selection
    from eurocheck.checks.evaluate import evaluate
    from eurocheck.compare import Column, key_responses
    from eurocheck.report import compare_context, context
    from eurocheck.results_json import result_document

    text = TTBI_3D.replace('speed_max = "300 km/h"', 'speed_max = "200 km/h"') + 'curve_radius = "100 m"\n'
    case = load(write_toml(text))
    result = analysis.run(case, workers=1)
    response = result.trains[0]
    assert not response.loaded.any() and math.isnan(response.phi_dyn) and np.isnan(response.speed_maxima("acceleration_max")).all()
    rule_sets = selection.select(case)
    checks = evaluate(rule_sets, result)
    document = result_document(result, checks)["trains"][0]
    assert document["phi_dyn"] is None and document["design_factor"] is None and document["design_deflection_m"] is None
    report = context.build(result, checks, rule_sets)
    row = report["trains"][0]
    assert row["acc_max"] == row["dis_max"] == row["phi_dyn"] == "not computed"
    assert report["design_effect"]["worst"] == "not computed"
    column = Column("as given", case, result, tuple(rule_sets), tuple(checks))
    keys = key_responses(column)
    assert keys["deck_acceleration_max"] is None and keys["deck_displacement_max_m"] is None
    cells = [row["cells"][0] for row in compare_context.response_rows([column]) if row["label"].startswith("peak deck")]
    assert len(cells) == 2 and all(c.startswith("not computed") for c in cells)
