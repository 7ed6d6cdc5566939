"""The 3D model's two-rail ballastless track (eurocheck.ttbi.track3d, _track_kernel3d): each rail
on its own vertical and lateral fasteners over the D5.1 slab (seed 002, Tables 2-4), on the
InBridge4EU D5.1 25 m slab bridge (seed 002, Table 1; examples/d51-slab-25m-ttbi) crossed by
HSLM-A3 in 3D (seed 002, Tables 6-10)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from eurocheck.bridges.build import build_bridge
from eurocheck.config.loader import load
from eurocheck.ttbi.crossing3d import Curve, conical_contact, crossing3d, flat_contact, from_vertical
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.model3d import WheelRailSpec, setup_3d
from eurocheck.ttbi.outcome3d import crossing_maxima_3d
from eurocheck.ttbi.simulate import crossing, hertz_constant
from eurocheck.ttbi.track import RAIL_60E1_LATERAL_I, ballasted_zhai, ballastless_d51
from eurocheck.ttbi import track3d, track3d_start
from eurocheck.ttbi.track3d import Track3DError, static_track_3d, track_3d
from test_curving_3d import CANT, no_bridge, power_car, unbalanced  # noqa: F401 (power_car: the HSLM-A1 power car fixture)

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "d51-slab-25m-ttbi" / "bridge.toml"
APPROACH = 50.0  # [m]
SPEED = 390 / 3.6  # [m/s]
#: below the catalogue HSLM-A3's linear critical speed on S1002/60E1 (about 205-275 km/h, see
#: tests/test_ttbi_3d_model.py): round-off is not amplified by hunting
STABLE_SPEED = 200 / 3.6  # [m/s]


@pytest.fixture(scope="module")
def case():
    case = load(EXAMPLE)
    return case, build_bridge(case, case.damping)[0].as_modal(), case.vehicles[0]


def _winkler_peak(P: float, k_fastener: float, spacing: float, EI: float) -> float:
    """w0 = P beta / (2 k), beta = (k / (4 EI))^(1/4), k = k_fastener / spacing: Hetenyi (1946),
    Beams on Elastic Foundation, the infinite beam under a point load."""
    k = k_fastener / spacing
    beta = (k / (4.0 * EI)) ** 0.25
    return P * beta / (2.0 * k)


def test_static_point_load_on_one_rail_against_the_winkler_beam():
    """A 50 kN lateral and a 100 kN vertical point load on the right rail at a fastener, far from
    the deck and the ends, no vehicle: the peak deflection within 3 % of the Winkler beam's
    (Hetenyi 1946, w0 = P beta / (2 k), the fasteners smeared, k = k_fastener / 0.588 m; the
    discrete supports make the difference). D5.1 values (seed 002, Tables 2-3): lateral 40 MN/m per
    rail seat, EI_z = 210 GPa x 512.3 cm4 (60E1, EN 13674-1 [verify]); vertical 22.4 MN/m, EI =
    210 GPa x 30.038e-6 m4, the slab grounded (subgrade 1e6 x stiffer) for the closed form's rigid
    base. The other rail stays undeflected laterally; vertically it follows the slab only."""
    model = dataclasses.replace(ballastless_d51(), k2=1e6 * ballastless_d51().k2)
    track = track_3d(model, -200.0, -50.0, 25.0)
    n = track.n
    x = float(track.x[n // 2])
    P = 50e3
    w, theta = static_track_3d(track, np.array([x]), np.array([0.0, 2 * P]), np.array([0.0, P]))
    lateral = w[3 * n : 4 * n]
    assert lateral.max() == pytest.approx(_winkler_peak(P, 40e6, 0.588, 210e9 * RAIL_60E1_LATERAL_I), rel=0.03)
    assert np.abs(w[2 * n : 3 * n]).max() == 0.0  # the left rail carries no lateral load
    vertical = w[n : 2 * n]
    assert vertical.max() == pytest.approx(_winkler_peak(2 * P, 22.4e6, 0.588, 210e9 * 30.038e-6), rel=0.03)
    assert np.abs(w[:n]).max() < 1e-6 * vertical.max()


def flat_tread_runs(case, model, approach: float, duration: float):
    """The vertical-plane crossing on `model` and the 3D one on flat treads (each wheel half the
    vertical model's Hertz constant, no creep) at the same step, the track started at rest as the
    vertical model starts it: (reference, 3D result, the 3D wheelset loads)."""
    c, bridge, train = case
    setup = setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, approach)
    flat = flat_contact(0.5 * hertz_constant(0.43), 0.43)
    reference = crossing(bridge, train, SPEED, setup.points, approach=approach, track=model, duration=duration, out_every=1)
    result = crossing3d(setup.bridge, setup.vehicle, flat, SPEED, setup.points, None, approach=approach, time_step=reference.time_step,
                        out_every=1, duration=duration, track=model, track_moving_start=False)  # fmt: skip
    wheelset = result.Q[0::2] + result.Q[1::2]
    assert wheelset.shape == reference.wheel_forces.shape
    return reference, result, wheelset


def symmetric_smooth_run(case, model, approach: float):
    """HSLM-A3 on straight smooth `model` track with S1002/60E1 at STABLE_SPEED until its first
    wheelsets are 5 m past the deck; asserts that every lateral output is zero to round-off."""
    c, bridge, train = case
    setup = setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, approach, track=model)
    duration = (approach + bridge.deck_length + 5.0) / STABLE_SPEED
    r = crossing3d(setup.bridge, setup.vehicle, setup.contact, STABLE_SPEED, setup.points, None, approach=approach, duration=duration, track=setup.track)
    Q0 = r.static_Q.mean()
    assert np.abs(r.Y).max() > 1e-3 * Q0  # each wheel pushes its rail outwards
    assert np.abs(r.wheelset_offset).max() < 1e-12
    assert np.abs(r.Y[0::2] + r.Y[1::2]).max() < 1e-9 * Q0
    assert np.abs(r.deck_lateral).max() < 1e-15 and np.abs(r.deck_lateral_acceleration).max() < 1e-9
    assert np.abs(r.carbody_lateral).max() < 1e-9


def test_track_alone_reproduces_the_vertical_plane_track_model(case):
    """Flat treads (no conicity, no creep, each wheel half the vertical model's Hertz constant) and
    the track started at rest as the vertical model starts it: over the first 0.3 s on the approach
    the 3D HSLM-A3's wheelset loads equal the vertical-plane model's on the ballastless track
    (simulate.crossing, D5.1 track, seed 002 Tables 2-4) to 1e-9: the vertical-plane train (bounce
    and pitch only, both wheels of a wheelset mirrored) and the 3D train with its lateral, roll and
    yaw freedoms at rest on the same two-rail track. (Until commit 3ad4e82 the reference was the
    vertical model's own whole-track kernel, which this comparison matched to 1e-9 too.)"""
    reference, _, wheelset = flat_tread_runs(case, ballastless_d51(), APPROACH, 0.3)
    assert np.abs(wheelset - reference.wheel_forces).max() < 1e-9 * reference.wheel_forces.max()
    assert np.ptp(reference.wheel_forces[0]) > 0.01 * reference.wheel_forces[0, 0]  # the start transient both share


#: every sampled output of a Crossing3DResult, and the per-wheel step counts
OUTPUTS = ("Q", "Y", "wheelset_offset", "deck_vertical", "deck_vertical_acceleration", "deck_lateral", "deck_lateral_acceleration",
           "carbody_vertical", "carbody_lateral", "flange_steps", "lift_off_steps")  # fmt: skip


def assert_same_bits(a, b) -> None:
    for name in OUTPUTS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.parametrize("model", [ballastless_d51(), ballasted_zhai()], ids=["ballastless", "ballasted"])
def test_lateral_rows_left_at_rest_change_no_number(case, model, monkeypatch):
    """Where no lateral force can reach the rails (the 3D HSLM-A3 on flat treads without creep,
    the bridge's vertical shapes alone), the kernel leaves the rails' and the sleepers' lateral
    rows at rest (track3d.lateral_rails_move): every output equals, to the last bit, that of the
    run that integrates every row. S1002 treads (contact angles) and the bridge's lateral shapes
    each need the lateral rows; the vertical-plane train on a cone of conicity 0 with creep
    (nothing to creep sideways with) does not."""
    c, bridge, train = case
    setup = setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, APPROACH)
    assert setup.bridge.lateral
    setup = dataclasses.replace(setup, bridge=dataclasses.replace(setup.bridge, lateral=False))
    flat = flat_contact(0.5 * hertz_constant(0.43), 0.43)
    chosen = []
    original = track3d.lateral_rails_move

    def spy(*args):
        chosen.append(original(*args))
        return chosen[-1]

    monkeypatch.setattr(track3d, "lateral_rails_move", spy)
    run = lambda: crossing3d(setup.bridge, setup.vehicle, flat, SPEED, setup.points, None, approach=APPROACH, duration=0.1, out_every=1, track=model)  # noqa: E731
    at_rest = run()
    monkeypatch.setattr(track3d, "lateral_rails_move", lambda *args: True)
    every_row = run()
    assert chosen == [False]
    assert_same_bits(at_rest, every_row)
    assert np.ptp(at_rest.Q[0]) > 0.01 * at_rest.Q[0, 0]  # the start transient: something to compare
    monkeypatch.setattr(track3d, "lateral_rails_move", spy)
    crossing3d(setup.bridge, setup.vehicle, setup.contact, STABLE_SPEED, setup.points, None, approach=APPROACH, duration=0.001, track=model)
    with_lateral_deck = dataclasses.replace(setup.bridge, lateral=True)
    crossing3d(with_lateral_deck, setup.vehicle, flat, SPEED, setup.points, None, approach=APPROACH, duration=0.001, track=model)
    level_cone = conical_contact(0.0, 0.43, 0.5 * hertz_constant(0.43), 1e7, 1e7)
    crossing3d(setup.bridge, from_vertical(train, 0.75, 0.43), level_cone, SPEED, setup.points, None, approach=APPROACH, duration=0.001, track=model)
    assert chosen[1:] == [True, True, False]


@pytest.mark.parametrize("model, moving", [(None, False), (ballastless_d51(), False), (ballastless_d51(), True), (ballasted_zhai(), False)],
                         ids=["rigid-rails", "ballastless", "ballastless-moving-start", "ballasted"])  # fmt: skip
def test_mirrored_sides_integrate_one_rail_seat_for_the_same_numbers(case, model, moving, monkeypatch):
    """The vertical-plane train on flat treads (crossing3d.from_vertical, flat_contact), the same
    level profile under both rails, the bridge's vertical shapes alone: every right wheel meets
    what its left wheel meets (crossing3d.sides_mirror), so the kernels take the left wheel's
    contact for it and, on the track, integrate the left rail seat alone. Every output equals, to
    the last bit, that of the kernels computing both sides from the same start (the two rail
    seats' mean, track3d.mirrored_seats: the sparse static solve's differ by round-off), on
    rigid rails, the slab track and ballast, with the track started at rest and moving. A profile
    on one rail alone does not mirror. (The D5.1 25 m bridge as a beam without torsion, seed 002 Table 1.)"""
    from eurocheck.bridges.continuous import Section, continuous_bridge
    from eurocheck.ttbi import _kernel3d, _track_kernel3d
    from eurocheck.ttbi import crossing3d as module
    from eurocheck.ttbi.crossing3d import Bridge3D, RailIrregularities

    _, _, train = case
    deck = Bridge3D.from_modal(continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3))  # D5.1 Table 1, no torsion
    vehicle = from_vertical(train, 0.75, 0.43)
    flat = flat_contact(0.5 * hertz_constant(0.43), 0.43)
    x = np.arange(-20.0, 80.0, 0.25)
    level = 1e-3 * np.sin(2 * np.pi * x / 7.0) * np.clip((x + 20.0) / 10.0, 0.0, 1.0)
    zero = np.zeros_like(x)
    chosen = []
    original = module.sides_mirror

    def spy(*args):
        chosen.append(original(*args))
        return chosen[-1]

    def run(z_right=level):
        rails = RailIrregularities(float(x[0]), 0.25, level, z_right, zero, zero)
        on_track = {} if model is None else {"track": model, "track_moving_start": moving}
        return crossing3d(deck, vehicle, flat, SPEED, [12.5], rails, approach=5.0, duration=0.3, out_every=1, **on_track)

    monkeypatch.setattr(module, "sides_mirror", spy)
    one_seat = run()
    one_rail_profile = run(zero)
    # the same start, the kernels told to compute both sides (the flag: after lateral_rails, or after lateral on rigid rails)
    kernel_module, name, flag = (_kernel3d, "integrate3d", 7) if model is None else (_track_kernel3d, "integrate3d_track", 6)
    kernel = getattr(kernel_module, name)
    told = []

    def both_sides(*args):
        told.append(args[flag])
        return kernel(*args[:flag], False, *args[flag + 1 :])

    monkeypatch.setattr(kernel_module, name, both_sides)
    both = run()
    assert chosen == [True, False, True] and told == [True]
    assert_same_bits(one_seat, both)
    assert np.abs(one_seat.deck_vertical_acceleration).max() > 0.1  # the train is on the deck
    assert np.abs(one_rail_profile.Q[0] - one_rail_profile.Q[1]).max() > 1e-3 * one_rail_profile.Q[0].max()  # the sides differ there


def test_moving_start_is_near_the_steady_support_passing(case):
    """The track starts with its deflection carried along with the train (-V dw/dx, the moving
    load's inertia -m V^2 w''): on flat treads the first wheel's load varies over the first
    0.05 s by under 2.5 % at 390 km/h (the steady support-passing variation at 0.588 m is about
    1.4 % there), against over 5 % when the track starts at rest (its static deflection at zero
    velocity, as the vertical model starts)."""
    c, bridge, train = case
    setup = setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, APPROACH)
    flat = flat_contact(0.5 * hertz_constant(0.43), 0.43)
    spread = {}
    for moving in (True, False):
        r = crossing3d(setup.bridge, setup.vehicle, flat, SPEED, setup.points, None, approach=APPROACH, duration=0.05, out_every=1,
                       track=ballastless_d51(), track_moving_start=moving)  # fmt: skip
        spread[moving] = np.ptp(r.Q[0]) / r.Q[0, 0]
    assert spread[True] < 0.025 and spread[False] > 0.05


def test_d51_crossing_on_the_two_rail_track_matches_the_vertical_plane_model(case):
    """Straight smooth track, HSLM-A3 at 390 km/h on the D5.1 25 m bridge, the ballastless track in
    both models: deck acceleration and displacement, carbody accelerations and the wheelset
    forces' extremes while on the deck within 0.5 % of the vertical-plane model's (issue 10,
    validation: "the vertical results equal today's vertical-plane model within 0.5 %"): the 3D
    train, its lateral, roll and yaw freedoms in play, against the vertical-plane train in bounce
    and pitch (since 3ad4e82 both through the same kernels); contact hertz="vertical"
    (model3d.vertical_tread_constants). On the deck: the vertical model starts its
    track at rest, whose transient (up to 8 % of the wheel loads) has decayed there."""
    c, bridge, train = case
    model = ballastless_d51()
    setup = setup_3d(train, bridge, WheelRailSpec(hertz="vertical"), None, c.output_points, APPROACH, track=model)
    reference = crossing(bridge, train, SPEED, setup.points, approach=APPROACH, track=model)
    result, m = crossing_maxima_3d(setup, SPEED, time_step=reference.time_step)
    assert m.deck_acceleration == pytest.approx(np.abs(reference.deck_acceleration).max(axis=1), rel=5e-3)
    assert m.deck_displacement == pytest.approx(np.abs(reference.deck_displacement).max(axis=1), rel=5e-3)
    assert np.abs(result.carbody_vertical).max(axis=1) == pytest.approx(np.abs(reference.carbody_acceleration).max(axis=1), rel=5e-3)
    wheelset = result.Q[0::2] + result.Q[1::2]

    def on_deck(r, forces, offsets):
        x = r.x_front0 + r.speed * r.time - offsets[:, None]
        on = (x >= 0.0) & (x <= bridge.deck_length)
        return np.where(on, forces, -np.inf).max(axis=1), np.where(on, forces, np.inf).min(axis=1)

    for mine, theirs in zip(on_deck(result, wheelset, setup.vehicle.wheelset_offsets), on_deck(reference, reference.wheel_forces, reference.wheel_offsets)):
        assert mine == pytest.approx(theirs, rel=5e-3)


def test_every_lateral_output_is_zero_for_symmetric_smooth_input(case):
    """Straight smooth track, the symmetric HSLM-A3 and bridge, S1002/60E1: every lateral output
    zero to round-off while the first wheelsets cross the deck at 200 km/h (issue 10, validation),
    though the wheels spread the rails (gauge widening under the treads' lateral forces). Above
    the critical speed (390 km/h) hunting amplifies the contact tables' 1e-13 m left/right
    asymmetry that the rails' spreading samples: there the offsets reach 1e-10 m."""
    symmetric_smooth_run(case, ballastless_d51(), APPROACH)


def test_a_track_without_lateral_values_is_refused(case):
    """A track without the lateral fastener and rail values is refused with a message naming
    what is missing (the ballasted track's own refusal: tests/test_track_3d_ballasted.py)."""
    c, bridge, train = case
    bare = dataclasses.replace(ballastless_d51(), lateral_k1=0.0)
    setup = setup_3d(train, bridge, WheelRailSpec(), None, c.output_points, APPROACH)
    with pytest.raises(TTBI3DError, match="lateral fastener"):
        crossing3d(setup.bridge, setup.vehicle, setup.contact, SPEED, setup.points, approach=APPROACH, duration=0.01, track=bare)


def test_ballastless_track_loads_with_the_3d_model_and_records_its_lateral_values(write_toml):
    """bridge.toml with model = "3d" and a [ttbi.track] table on the ballastless preset loads: the
    lateral fastener values given replace D5.1's (Table 3, seed 002), those not given are recorded
    as defaults with their source, the note of ttbi.track names the two rails; the same lateral
    key with the vertical-plane model is refused naming the key (exit status 2 path: InputError)."""
    from conftest import MINIMAL

    from eurocheck.errors import InputError
    from eurocheck.ttbi.outputs import track_model

    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"').replace('type = "ballasted"', 'type = "ballastless"')
    table = '[ttbi.track]\nlateral_pad_stiffness_per_rail_seat = "30 MN/m"\n'
    case = load(write_toml(text + '[ttbi]\nmodel = "3d"\n' + table))
    defaults = {s.key: s for s in case.defaults_applied}
    assert "ttbi.track.lateral_pad_stiffness_per_rail_seat" not in defaults
    assert "D5.1 (seed 002) Table 3" in defaults["ttbi.track.lateral_pad_damping_per_support"].note
    assert "EN 13674-1" in defaults["ttbi.track.rail_lateral_bending_stiffness_per_track"].note
    model = track_model(case.ttbi.track)
    assert model.lateral_k1 == pytest.approx(60e6) and model.lateral_c1 == pytest.approx(80e3)
    plain = load(write_toml(text + '[ttbi]\nmodel = "3d"\ntrack = "ballastless"\n'))
    assert "two rails, each on vertical and lateral fasteners" in next(s for s in plain.settings if s.key == "ttbi.track").note
    with pytest.raises(InputError) as info:
        load(write_toml(text + '[ttbi]\nmodel = "vertical"\n' + table))
    assert any(p.key == "ttbi.track.lateral_pad_stiffness_per_rail_seat" and "ttbi.model = '3d'" in p.expected for p in info.value.problems)


@pytest.mark.parametrize("track, start_error, early_error", [(ballastless_d51(), 0.005, 0.015), (ballasted_zhai(), 0.05, 0.05)], ids=["ballastless", "ballasted"])
def test_steady_curving_on_the_two_rail_track_balances_the_unbalanced_centrifugal_force(power_car, track, start_error, early_error):
    """The HSLM-A1 power car of tests/test_curving_3d.py (D5.1, seed 002, Tables 6-10) on a 2000 m
    right curve with 100 mm cant at 190 km/h (112 mm cant deficiency) on the D5.1 two-rail track
    and on the ballasted one (whose sleepers sway on the ballast), no bridge: the sum of the
    wheels' lateral forces equals -m a_u within 1 % and the load transfer between the rails
    2 a_u sum m_b h_b / s within 1.5 % (the quasi-static closed forms of that module's docstring,
    Iwnicki (ed., 2006) ch. 8 [verify chapter]), as on rigid rails: the rails' flexibility does
    not change the statics.

    The start on the deflected rails (the vehicle re-seated on both rails' own lateral and
    vertical deflections, carried along with their inertia and damping) against a run started
    30 m earlier, at the same places (the same fasteners passing): the first wheelset's lateral
    force at the start within 0.5 % on the slab track, within 5 % on the ballasted one (measured
    0.09 % and 4.1 %: track3d.static_track_3d), over the first 0.1 s within 1.5 % and 5 %
    (measured 1.2 % and 4.1 %), and within 1.5 % of it from 0.1 s on (0.3 % and 1.4 %)."""
    car, vehicle, contact, b0 = power_car
    speed = 190 / 3.6
    result = crossing3d(no_bridge(), vehicle, contact, speed, [0.5], approach=10.0, duration=0.5, curve=Curve(2000.0, CANT), track=track)
    tail = result.time > result.time[-1] - 0.25
    mass = sum(b.mass for b in car.bodies)
    a_u = unbalanced(2000.0, speed, b0)
    assert result.Y[:, tail].sum(axis=0).mean() == pytest.approx(-mass * a_u, rel=0.01)
    transfer = (result.Q[0::2] - result.Q[1::2])[:, tail].sum(axis=0).mean()
    assert transfer == pytest.approx(2 * a_u * sum(b.mass * b.cg_height for b in car.bodies) / (2 * b0), rel=0.015)
    earlier = crossing3d(no_bridge(), vehicle, contact, speed, [0.5], approach=40.0, duration=1.1, curve=Curve(2000.0, CANT), track=track)
    first = result.Y[0] + result.Y[1]
    steady = np.interp(result.time + 30.0 / speed, earlier.time, earlier.Y[0] + earlier.Y[1])
    assert first[0] == pytest.approx(steady[0], rel=start_error)
    assert np.abs(first[result.time < 0.1] - steady[result.time < 0.1]).max() < early_error * abs(steady[0])
    later = (result.time >= 0.1) & (result.time <= 0.45)
    assert np.abs(first[later] - steady[later]).max() < 0.015 * abs(steady[0])


def test_curving_start_where_newton_fails_on_the_deflected_rails_is_found_by_continuation(power_car, monkeypatch):
    """Where Newton finds no steady state on the deflected rails from the re-seated vehicle (the
    full HSLM-A3 on the slab track, 5000 m curve, 100 mm cant, 300 km/h: "no step along Newton's
    direction lowers the residual"; a crossing there takes minutes, so the failure is forced here),
    the start moves the rails there by continuation from the last rails solved, the level rails'
    steady state first. The HSLM-A1 power car of the test above with every direct Newton on the
    deflected rails made to fail, so that every pass's state comes from the continuation alone:
    it starts with every wheel's lateral and vertical force within 1e-6 N of the start found
    directly (measured 1.6e-9 N and 1.5e-8 N, on forces up to 19 kN lateral and 102 kN vertical: the
    same fixed point, reached within the two routes' tolerances), and the continuation took more
    than one step per pass (4 passes, 53 Newtons). A continuation that stalls names where and why."""
    car, vehicle, contact, b0 = power_car
    speed, curve = 190 / 3.6, Curve(2000.0, CANT)

    def start():
        run = crossing3d(no_bridge(), vehicle, contact, speed, [0.5], approach=10.0, duration=1e-3, curve=curve, track=ballastless_d51())
        return run.Y[:, 0], run.Q[:, 0]

    direct = start()
    newton, continued_on_rails = track3d_start._steady_on_rails, track3d_start._continued_on_rails
    state = {"inside": False, "passes": 0, "steps": 0}

    def counted_continuation(*args, **kwargs):
        state["inside"], state["passes"] = True, state["passes"] + 1
        try:
            return continued_on_rails(*args, **kwargs)
        finally:
            state["inside"] = False

    def newton_inside_the_continuation_only(*args, **kwargs):
        if not state["inside"]:
            raise Track3DError("forced: no step along Newton's direction lowers the residual")
        state["steps"] += 1
        return newton(*args, **kwargs)

    monkeypatch.setattr(track3d_start, "_continued_on_rails", counted_continuation)
    monkeypatch.setattr(track3d_start, "_steady_on_rails", newton_inside_the_continuation_only)
    continued = start()
    assert state["passes"] >= 1 and state["steps"] > state["passes"]
    assert np.abs(continued[0] - direct[0]).max() < 1e-6 and np.abs(continued[1] - direct[1]).max() < 1e-6

    def always_fails(*args, **kwargs):
        raise Track3DError("forced failure")

    monkeypatch.setattr(track3d_start, "_steady_on_rails", always_fails)
    with pytest.raises(TTBI3DError, match=r"stalled at 0 % of the way \(forced failure\)"):
        start()


def test_a_run_longer_than_the_route_stays_on_the_rails(power_car):
    """A `duration` beyond the route (approach, deck, vehicle and approach again) lays the rails
    under the whole run: the HSLM-A1 power car on straight smooth slab track, no bridge, 10 m
    approach (a 46 m route), for 1.5 s at 190 km/h (79 m) keeps its wheel loads at its weight
    (it diverged when the rails ended at the route's end)."""
    car, vehicle, contact, b0 = power_car
    result = crossing3d(no_bridge(), vehicle, contact, 190 / 3.6, [0.5], approach=10.0, duration=1.5, track=ballastless_d51())
    weight = sum(b.mass for b in car.bodies) * 9.81
    assert result.time[-1] == pytest.approx(1.5, abs=1e-3)
    assert result.Q[:, -1].sum() == pytest.approx(weight, rel=0.02)
