"""3D rail vehicles: the vertical restriction, static wheel loads per rail, closed-form modes."""

import numpy as np
import pytest
import scipy.linalg

from eurocheck.trains.hslm import HSLM_A_NAMES, HSLM_A_TABLE
from eurocheck.ttbi import freight_wagon
from eurocheck.ttbi.catalogue import VEHICLE_NAMES, vehicle_train
from eurocheck.ttbi.vehicle_modes import bounce_frequency, pitch_frequency, sway_frequencies, yaw_frequency
from eurocheck.ttbi.vehicles import G, HSLM_3D, Body, Suspension, VehicleTrain, conventional_cars, sprung_mass_train


def _vertical_matrices_before_3d(vehicle):
    """The vertical-plane assembly as it was before the 3D description (outer products of the
    relative compression of every centreline spring): the reference for the restriction."""
    bounce, pitch = vehicle.dof_index()
    n = int(max(bounce.max(), pitch.max()) + 1)
    mass = np.zeros(n)
    for i, body in enumerate(vehicle.bodies):
        mass[bounce[i]] = body.mass
        if pitch[i] >= 0:
            mass[pitch[i]] = body.inertia
    K, C = np.zeros((n, n)), np.zeros((n, n))
    for s in vehicle.suspensions:
        row = np.zeros(n)
        for body, at, sign in ((s.upper, s.upper_at, 1.0), (s.lower, s.lower_at, -1.0)):
            row[bounce[body]] += sign
            if pitch[body] >= 0:
                row[pitch[body]] += sign * vehicle.lever(body, at)
        K += s.stiffness * np.outer(row, row)
        C += s.damping * np.outer(row, row)
    return mass, K, C


CATALOGUE = list(HSLM_A_NAMES) + list(VEHICLE_NAMES)


@pytest.mark.parametrize("name", CATALOGUE)
def test_vertical_restriction_equals_the_vertical_plane_matrices(name):
    """The 3D matrices restricted to bounce and pitch equal the vertical-plane assembly of before,
    for every catalogue train; and so do those of the vehicle with its lateral freedoms removed."""
    vehicle = vehicle_train(name)
    reference = _vertical_matrices_before_3d(vehicle)
    for got in (vehicle.matrices(), vehicle.vertical_plane().matrices_3d().vertical()):
        for a, b in zip(got, reference):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9 * np.abs(b).max())
    planar = vehicle.vertical_plane().matrices_3d()
    np.testing.assert_array_equal(planar.dofs.vertical, np.arange(planar.dofs.size))


@pytest.mark.parametrize("name", ["HSLM-A1", "HSLM-A10", "Gondola-18-100-empty-23"])
def test_symmetric_vehicle_has_no_vertical_lateral_coupling(name):
    """Left and right springs of a symmetric vehicle cancel in the bounce-roll terms: the vertical
    and lateral DOFs are uncoupled in K and C (exactly zero, not merely small)."""
    m = vehicle_train(name).matrices_3d()
    v, lat = m.dofs.vertical, m.dofs.lateral
    assert lat.size > 0
    assert np.all(m.K[np.ix_(v, lat)] == 0.0) and np.all(m.C[np.ix_(v, lat)] == 0.0)


def test_hslm_dof_map_gives_the_freedoms_of_the_brief():
    """Carbodies and bogies sway, bounce, roll, pitch and yaw; wheelsets sway, bounce, roll, yaw."""
    vehicle = vehicle_train("HSLM-A3")
    d = vehicle.matrices_3d().dofs
    wheelsets = set(vehicle.wheels)
    for i in range(len(vehicle.bodies)):
        expected = {"y", "z", "roll", "yaw"} if i in wheelsets else {"y", "z", "roll", "pitch", "yaw"}
        assert set(d.of(i)) == expected
    assert d.size == 5 * (len(vehicle.bodies) - len(wheelsets)) + 4 * len(wheelsets)


def test_hslm_carries_d51_table_10_inertias():
    """seed 002 (D5.1), Table 10: I_cb,x 119,328, I_cb,z 1,957,888, I_b,x 2,835, I_b,z 4,235,
    I_w,x = I_w,z = 1,000 kg m2 are on the carbody, bogie and wheelset roll and yaw DOFs."""
    vehicle = vehicle_train("HSLM-A5")
    m = vehicle.matrices_3d()
    carbody = next(i for i, b in enumerate(vehicle.bodies) if b.name == "coach 1")
    bogie = next(i for i, b in enumerate(vehicle.bodies) if b.name == "shared bogie 1")
    wheel = vehicle.wheels[0]
    for body, roll, yaw in ((carbody, 119_328.0, 1_957_888.0), (bogie, 2835.0, 4235.0), (wheel, 1000.0, 1000.0)):
        assert m.mass[m.dofs.roll[body]] == roll and m.mass[m.dofs.yaw[body]] == yaw


@pytest.mark.parametrize("name", HSLM_A_NAMES)
def test_hslm_static_wheel_loads_per_rail_are_half_the_axle_load(name):
    """EN 1991-2 Annex E, Table E.4: every HSLM-A axle carries P; D5.1 (seed 002, section 3.2)
    fitted the carbody masses to it. Each wheel carries P/2 (within 0.02 %: the tables print the
    fitted masses to 10 kg), left equal to right,
    and all wheels together carry the train's weight."""
    vehicle = vehicle_train(name)
    loads = vehicle.static_wheel_loads_per_rail()
    P = HSLM_A_TABLE[name][3] * 1e3
    np.testing.assert_allclose(loads, P / 2, rtol=2e-4)
    np.testing.assert_allclose(loads[:, 0], loads[:, 1], rtol=1e-12)
    total = G * sum(b.mass for b in vehicle.bodies)
    assert loads.sum() == pytest.approx(total, rel=1e-10)
    np.testing.assert_allclose(loads.sum(axis=1), vehicle.static_wheel_loads(), rtol=1e-10)


def test_conventional_car_wheel_loads_are_the_weight_shares():
    """Statics of a symmetric car on two bogies: each of its 8 wheels carries
    g (m_c / 8 + m_b / 4 + m_w / 2), the same on both rails."""
    car = conventional_cars("car", 1, 40_000.0, 2e6, 17.5, 3000.0, 3000.0, 2.5, 1800.0, 1.2e6, 2e4, 5e5, 4e4, 25.0, "test", HSLM_3D)
    loads = car.static_wheel_loads_per_rail()
    np.testing.assert_allclose(loads, G * (40_000.0 / 8 + 3000.0 / 4 + 1800.0 / 2), rtol=1e-10)


def _carbody_on_held_bogies(m, I_x, I_y, I_z, l, k_z, k_y, k_x, b, h, c_yaw=0.0, b_yaw=0.0, k_roll=0.0):
    """A carbody at offset l on two bogies at 0 and 2 l, the bogies then held (their DOFs removed)."""
    cg = 1.5
    bodies = (
        Body("bogie 1", 3000.0, 1000.0, 0.0, 1000.0, 1000.0, 0.5, lateral=True),
        Body("bogie 2", 3000.0, 1000.0, 2 * l, 1000.0, 1000.0, 0.5, lateral=True),
        Body("carbody", m, I_y, l, I_x, I_z, cg, lateral=True),
    )
    springs = []
    for bogie, x in ((0, 0.0), (1, 2 * l)):
        springs.append(Suspension(2, x, bogie, x, k_z, 0.0, k_x, k_y, 0.0, 0.0, b, cg - h, k_roll))
        if c_yaw:
            springs.append(Suspension(2, x, bogie, x, 0.0, 0.0, 0.0, 0.0, c_yaw, 0.0, b_yaw, cg - h))
    vehicle = VehicleTrain("one carbody", bodies, tuple(springs), (0, 1), ((2, 0.0), (2, 2 * l)), "test")
    mats = vehicle.matrices_3d()
    free = np.array(sorted(mats.dofs.of(2).values()))
    return mats, free


def _frequencies(mats, free):
    w2 = scipy.linalg.eigh(mats.K[np.ix_(free, free)], np.diag(mats.mass[free]), eigvals_only=True)
    return np.sqrt(w2) / (2 * np.pi)


CARBODY = dict(m=29_200.0, I_x=119_328.0, I_y=1.19e6, I_z=1_957_888.0, l=8.75, k_z=700e3, k_y=240e3, k_x=2500e3, b=1.01, h=0.95)


def test_carbody_frequencies_match_the_closed_forms():
    """Carbody of HSLM-A3 (seed 002 Tables 6, 9, 10) on its secondary springs, bogies held: the
    five eigenfrequencies of the assembled 3D matrices equal the closed forms (bounce
    sqrt(2 k_z / m), pitch sqrt(2 k_z l^2 / I_y), yaw sqrt((2 k_y l^2 + 2 k_x b^2) / I_z), and
    the lower and upper sway roots of the 2x2 lateral-roll determinant) to 1e-9."""
    p = CARBODY
    mats, free = _carbody_on_held_bogies(**p)
    expected = sorted(
        [bounce_frequency(p["k_z"], p["m"]), pitch_frequency(p["k_z"], p["l"], p["I_y"]), yaw_frequency(p["k_y"], p["k_x"], p["l"], p["b"], p["I_z"])]
        + list(sway_frequencies(p["m"], p["I_x"], p["k_y"], p["k_z"], p["b"], p["h"]))
    )
    np.testing.assert_allclose(_frequencies(mats, free), expected, rtol=1e-9)


def test_sway_closed_form_decouples_when_the_springs_are_at_the_centre_of_gravity():
    """With h = 0 the sway roots are pure lateral sqrt(2 k_y / m) and pure roll
    sqrt(2 k_z b^2 / I_x) (the 2x2 determinant becomes diagonal)."""
    p = CARBODY
    lower, upper = sway_frequencies(p["m"], p["I_x"], p["k_y"], p["k_z"], p["b"], 0.0)
    pure = sorted([np.sqrt(2 * p["k_y"] / p["m"]), np.sqrt(2 * p["k_z"] * p["b"] ** 2 / p["I_x"])])
    np.testing.assert_allclose([lower, upper], np.array(pure) / (2 * np.pi), rtol=1e-12)


def test_lateral_springs_below_the_centre_couple_sway_and_roll():
    """Energy of a lateral spring at h below the centre (elongation y - h phi): K_y,phi = -2 k_y h,
    K_phi,phi = 2 k_z b^2 + 2 k_y h^2 + 2 k_roll for two stages with anti-roll bars; a yaw damper
    pair at +-b_d gives C_psi,psi = 2 c_d b_d^2."""
    p = dict(CARBODY, c_yaw=250e3, b_yaw=1.3, k_roll=1.5e6)
    mats, _ = _carbody_on_held_bogies(**p)
    d = mats.dofs.of(2)
    y, roll, yaw = d["y"], d["roll"], d["yaw"]
    assert mats.K[y, roll] == pytest.approx(-2 * p["k_y"] * p["h"], rel=1e-12)
    assert mats.K[roll, roll] == pytest.approx(2 * p["k_z"] * p["b"] ** 2 + 2 * p["k_y"] * p["h"] ** 2 + 2 * p["k_roll"], rel=1e-12)
    assert mats.C[yaw, yaw] == pytest.approx(2 * p["c_yaw"] * p["b_yaw"] ** 2, rel=1e-12)


def test_gondola_reproduces_seed_001_frequencies():
    """Seed 001, Table 1: the empty gondola car's upper lateral roll 2.42 Hz and bounce 4.89 Hz.
    The spring sets are fitted to them through the closed forms; the full car (bogie frames and
    axle boxes included, wheelsets held) must keep both within 0.5 %."""
    vehicle = freight_wagon.gondola_18_100(1)
    mats = vehicle.matrices_3d()
    held = np.concatenate([list(mats.dofs.of(w).values()) for w in vehicle.wheels])
    free = np.setdiff1d(np.arange(mats.dofs.size), held)
    f = _frequencies(mats, free)
    assert f[0] == pytest.approx(2.42, rel=5e-3)
    assert np.min(np.abs(f - 4.89)) / 4.89 < 5e-3


def test_gondola_axle_load_is_the_seed_linear_weight():
    """Seed 001, eq. 8: the train weighs 1.8 tf/m; a car of 13.92 m [assumed] on four axles
    carries 1.8 t/m x 13.92 m x g / 4 per axle, half of it per wheel."""
    loads = freight_wagon.gondola_18_100(1).static_wheel_loads_per_rail()
    np.testing.assert_allclose(loads, 1.8e3 * 13.92 * G / 8, rtol=1e-10)


def test_vehicle_without_lateral_data_is_its_own_vertical_plane():
    """A sprung-mass train has no lateral data: its 3D DOFs are the vertical ones."""
    vehicle = sprung_mass_train("masses", 10_000.0, 1e6, 1e4, 500.0, [0.0, 5.0])
    mats = vehicle.matrices_3d()
    assert mats.dofs.lateral.size == 0
    np.testing.assert_allclose(vehicle.static_wheel_loads_per_rail().sum(axis=1), vehicle.static_wheel_loads(), rtol=1e-12)


#: One 25 m car of [[ttbi.cars]] with the vertical-plane keys, and its required 3D keys.
CAR_TOML = (
    '\n[[ttbi.cars]]\nname = "3D cars"\ncars = 1\ncar_length = "25 m"\nbogie_distance = "17.5 m"\nwheelbase = "2.5 m"\n'
    'carbody_mass = "29.2 t"\ncarbody_pitch_inertia = "1.19e6 kg*m^2"\nbogie_mass = "3500 kg"\nbogie_pitch_inertia = "1240 kg*m^2"\n'
    'wheelset_mass = "2000 kg"\nprimary_stiffness = "1380 kN/m"\nprimary_damping = "20 kN*s/m"\nsecondary_stiffness = "700 kN/m"\n'
    'secondary_damping = "43 kN*s/m"\n'
)
CAR_3D_TOML = (
    'carbody_roll_inertia = "119328 kg*m^2"\ncarbody_yaw_inertia = "1957888 kg*m^2"\ncarbody_cg_height = "1.712 m"\n'
    'bogie_roll_inertia = "2835 kg*m^2"\nbogie_yaw_inertia = "4235 kg*m^2"\nbogie_cg_height = "0.5 m"\n'
    'wheelset_roll_inertia = "1000 kg*m^2"\nwheelset_yaw_inertia = "1000 kg*m^2"\nwheelset_cg_height = "0.43 m"\n'
    'primary_stiffness_x = "12500 kN/m"\nprimary_stiffness_y = "120000 kN/m"\nprimary_damping_x = "9 kN*s/m"\n'
    'primary_damping_y = "27.9 kN*s/m"\nprimary_semi_spacing = "1.05 m"\nprimary_height = "0.78 m"\n'
    'secondary_stiffness_x = "2500 kN/m"\nsecondary_stiffness_y = "240 kN/m"\nsecondary_damping_x = "30 kN*s/m"\n'
    'secondary_damping_y = "30 kN*s/m"\nsecondary_semi_spacing = "1.01 m"\nsecondary_height = "0.7585 m"\n'
)
#: The optional 3D keys: anti-roll bar and yaw dampers.
CAR_3D_OPTIONAL_TOML = 'anti_roll_stiffness = "2 MN*m/rad"\nyaw_damping = "250 kN*s/m"\nyaw_damper_semi_spacing = "1.3 m"\n'


def test_custom_3d_car_from_bridge_toml(write_toml):
    """[[ttbi.cars]] with the 3D keys: the car's carbody on its held bogies has the yaw of the
    closed form sqrt((2 k_y l^2 + 2 k_x b^2) / I_z) (l = 8.75 m), its bogies' yaw damping and roll
    stiffness are the sums of the spring-pair energies (yaw damper c b^2, anti-roll bar, lateral
    springs at their heights), and the vertical restriction is the plain car's."""
    from conftest import MINIMAL

    from eurocheck.config.loader import load

    base = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + CAR_TOML
    car = load(write_toml(base + CAR_3D_TOML + CAR_3D_OPTIONAL_TOML)).vehicles[-1]
    plain = load(write_toml(base, "plain.toml")).vehicles[-1]
    for a, b in zip(car.matrices(), plain.matrices()):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9 * np.abs(b).max())
    mats = car.matrices_3d()
    carbody = next(i for i, b in enumerate(car.bodies) if b.name == "car 1")
    bogie = next(i for i, b in enumerate(car.bodies) if b.name == "car 1 bogie 1")
    free = np.array(sorted(mats.dofs.of(carbody).values()))
    f = _frequencies(mats, free)
    assert np.min(np.abs(f - yaw_frequency(240e3, 2500e3, 8.75, 1.01, 1_957_888.0))) < 1e-9
    yaw = mats.dofs.yaw[bogie]
    # secondary and yaw-damper pairs, two primary longitudinal pairs, two primary lateral dampers at +-1.25 m
    assert mats.C[yaw, yaw] == pytest.approx(30e3 * 1.01**2 + 250e3 * 1.3**2 + 2 * 9e3 * 1.05**2 + 2 * 27.9e3 * 1.25**2, rel=1e-12)
    roll = mats.dofs.roll[bogie]
    h_p, h_s = 0.78 - 0.5, 0.7585 - 0.5
    assert mats.K[roll, roll] == pytest.approx(2 * 1380e3 * 1.05**2 + 700e3 * 1.01**2 + 2e6 + 240e3 * h_s**2 + 2 * 120_000e3 * h_p**2, rel=1e-12)


def test_custom_3d_car_needs_every_3d_key(write_toml):
    """A [[ttbi.cars]] entry with some 3D keys but not all is refused, naming the missing ones."""
    from conftest import MINIMAL

    from eurocheck.config.loader import load
    from eurocheck.errors import InputError

    text = MINIMAL.replace('method = "moving_load"', 'method = "ttbi"') + CAR_TOML + 'carbody_roll_inertia = "119328 kg*m^2"\n'
    with pytest.raises(InputError) as info:
        load(write_toml(text))
    assert any("primary_height" in p.found for p in info.value.problems)


def test_crossing_inputs_of_a_vertical_vehicle_are_its_vertical_model():
    """The integrator's inputs of a vertical-plane vehicle: its matrices, gravity, the bounce DOF of
    each wheel(set) with no lateral ones, and the carbody channels z + lever theta at the pivots."""
    from eurocheck.ttbi.vehicles_3d import crossing_inputs

    vehicle = vehicle_train("Shinkansen-S300-8")
    got = crossing_inputs(vehicle)
    mass, K, C = vehicle.matrices()
    np.testing.assert_array_equal(got["mass"], mass)
    np.testing.assert_allclose(got["stiffness"].toarray(), K, rtol=0, atol=0)
    np.testing.assert_array_equal(got["gravity"], vehicle.gravity())
    bounce, pitch = vehicle.dof_index()
    np.testing.assert_array_equal(got["wheelset_dofs"][:, 1], bounce[list(vehicle.wheels)])
    assert np.all(got["wheelset_dofs"][:, [0, 2, 3]] == -1) and got["lateral_channels"] == ()
    expected = tuple(((int(bounce[c]), 1.0), (int(pitch[c]), vehicle.lever(c, at))) for c, at in vehicle.pivots)
    assert got["vertical_channels"] == expected


def test_crossing_inputs_of_hslm_give_every_wheelset_its_four_freedoms():
    """HSLM-A1 in 3D: every wheelset has y, z, roll, yaw DOFs, r0 its centre height 0.43 m
    [assumed], and a lateral channel per pivot (y + s psi at the centre-of-gravity height)."""
    from eurocheck.ttbi.vehicles_3d import crossing_inputs

    vehicle = vehicle_train("HSLM-A1")
    got = crossing_inputs(vehicle)
    assert np.all(got["wheelset_dofs"] >= 0) and np.all(got["r0"] == 0.43)
    assert len(got["lateral_channels"]) == len(vehicle.pivots)
    d = vehicle.matrices_3d().dofs
    carbody, at = vehicle.pivots[0]
    assert dict(got["lateral_channels"][0]) == {int(d.y[carbody]): 1.0, int(d.yaw[carbody]): vehicle.bodies[carbody].offset - at}


def test_lateral_load_transfers_wheel_load_as_the_statics_about_the_rail_level():
    """Rigid-body statics: a steady lateral force F to the right at the carbody's centre of gravity,
    H above the rails, is resisted at rail level; the moments about the track centre give
    sum (Q_right - Q_left) b0 = F H, and the vertical loads still sum to the weight."""
    from eurocheck.ttbi.vehicles_3d import CONTACT_SEMI_SPACING, wheel_loads_per_rail

    vehicle = conventional_cars("car", 1, 40_000.0, 2e6, 17.5, 3000.0, 3000.0, 2.5, 1800.0, 1.2e6, 2e4, 5e5, 4e4, 25.0, "test", HSLM_3D)
    mats = vehicle.matrices_3d()
    carbody = next(i for i, b in enumerate(vehicle.bodies) if b.name == "car 1")
    F = 20e3
    force = vehicle.gravity_3d()
    force[mats.dofs.y[carbody]] += F
    loads = wheel_loads_per_rail(mats, vehicle.bodies, vehicle.wheels, force)
    transfer = (loads[:, 1] - loads[:, 0]).sum() * CONTACT_SEMI_SPACING
    assert transfer == pytest.approx(F * HSLM_3D.carbody.cg_height, rel=1e-9)
    assert loads.sum() == pytest.approx(G * sum(b.mass for b in vehicle.bodies), rel=1e-12)
