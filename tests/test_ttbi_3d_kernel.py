"""The 3D crossing integrator (issue 10): two rails, lateral, roll and yaw, contact with creep.
Validated as the vertical-plane model's kernel (the numbers of the kernel it replaced), symmetry, Klingel's kinematic wavelength, the
eigenvalues of a linearised suspended wheelset and the statics of flange contact."""

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
import scipy.sparse

from eurocheck.bridges.continuous import Section, continuous_bridge
from eurocheck.bridges.modal import spline_pieces
from eurocheck.ttbi.crossing3d import Bridge3D, RailIrregularities, Vehicle3D, conical_contact, crossing3d, flat_contact, from_vertical, time_step_3d
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.states3d import static_state_3d, static_wheel_loads
from eurocheck.ttbi.simulate import WHEEL_RADIUS, crossing, hertz_constant, static_state, time_step_for
from eurocheck.ttbi.sweep import profiles
from eurocheck.ttbi.track import ballasted_zhai, ballastless_d51
from eurocheck.ttbi.vehicles import G, sprung_mass_train

C_H = hertz_constant(WHEEL_RADIUS)  # [N/m^1.5]
R0, B0 = 0.46, 0.75  # [m] [assumed] a typical wheel radius and half the contact-point spacing
K_CREEP = 5e6 / 50e3 ** (2 / 3)  # [N^(1/3)]: f11 = f22 = 5 MN at N = 50 kN (Kalker's order for a 0.46 m wheel) [assumed]


def no_bridge() -> Bridge3D:
    """A one-mode bridge far from the vehicle (the wheels stay on rigid ground)."""
    return Bridge3D(np.array([30.0]), np.array([0.01]), np.array([1e4, 1e4 + 1.0]), np.zeros((4, 1, 4, 1)), 1.0, True)


def symmetric_bridge(L=25.0, mass=15e3, b=0.75) -> Bridge3D:
    """A simple span's first bending (4 Hz), torsion (9 Hz) and lateral (6 Hz) modes, sine shapes,
    mass-normalised, the same at both rails (torsion: opposite vertical at the rails, +-b theta)."""
    x = np.linspace(0.0, L, 41)
    s = np.sin(np.pi * x / L) / np.sqrt(mass * L / 2)
    zero = np.zeros_like(s)
    shapes = [np.array(rows) for rows in ([s, -b * s, zero], [s, b * s, zero], [zero, zero, s], [zero, zero, s])]
    coefficients = np.array([spline_pieces(x, rows).coefficients.transpose(1, 2, 0) for rows in shapes])
    omega = 2 * np.pi * np.array([4.0, 9.0, 6.0])
    return Bridge3D(omega, np.full(3, 0.02), x, np.ascontiguousarray(coefficients), L, True)


def point_rows(dofs: dict, a: float, s: float, h: float, n: int) -> np.ndarray:
    """Rows (x, y, z) of the displacement of the point a ahead, s right and h below a body's centre:
    u_x = -s psi + h theta, u_y = y + a psi - h phi, u_z = z + s phi - a theta (module frame)."""
    rows = np.zeros((3, n))
    for direction, terms in enumerate((
        (("yaw", -s), ("pitch", h)),
        (("y", 1.0), ("yaw", a), ("roll", -h)),
        (("z", 1.0), ("roll", s), ("pitch", -a)),
    )):  # fmt: skip
        for name, coefficient in terms:
            if name in dofs:
                rows[direction, dofs[name]] += coefficient
    return rows


def car_3d(cars: int = 1) -> Vehicle3D:
    """Symmetric cars: carbody and two bogies (y, z, roll, pitch, yaw), four wheelsets (y, z, roll,
    yaw); primary springs at the axleboxes (b = 1.0 m), secondary at b = 1.0 m, yaw dampers.
    Values of a typical passenger coach [assumed: for the kernel's tests, not a catalogue vehicle]."""
    bodies, n = [], 0  # (dofs, mass list, offset)
    masses = []

    def body(names, inertia_by_name, offset):
        nonlocal n
        dofs = {name: n + i for i, name in enumerate(names)}
        n += len(names)
        masses.extend(inertia_by_name[name] for name in names)
        bodies.append((dofs, offset))
        return len(bodies) - 1

    springs, wheelsets, vertical, lateral = [], [], [], []
    car_length, bogie_distance, wheelbase = 26.0, 19.0, 2.5
    for c in range(cars):
        front = c * car_length
        centre = front + wheelbase / 2 + bogie_distance / 2
        carbody = body(("y", "z", "roll", "pitch", "yaw"), dict(y=40e3, z=40e3, roll=60e3, pitch=1.9e6, yaw=1.8e6), centre)
        for bogie_centre in (centre - bogie_distance / 2, centre + bogie_distance / 2):
            bogie = body(("y", "z", "roll", "pitch", "yaw"), dict(y=2.6e3, z=2.6e3, roll=1.7e3, pitch=1.8e3, yaw=2.0e3), bogie_centre)
            for side in (-1.0, 1.0):
                at = centre - bogie_centre  # the bogie centre lies `-at` ahead of the carbody centre
                springs.append((carbody, (at, side * 1.0, 0.0), bogie, (0.0, side * 1.0, 0.0), (1.5e5, 1.5e5, 3.0e5), (0.0, 3.0e4, 3.0e4)))
                springs.append((carbody, (at, side * 1.3, 0.0), bogie, (0.0, side * 1.3, 0.0), (0.0, 0.0, 0.0), (2.0e5, 0.0, 0.0)))  # yaw damper
            for axle in (bogie_centre - wheelbase / 2, bogie_centre + wheelbase / 2):
                w = body(("y", "z", "roll", "yaw"), dict(y=1.8e3, z=1.8e3, roll=1.0e3, yaw=1.0e3), axle)
                wheelsets.append(w)
                for side in (-1.0, 1.0):
                    springs.append((bogie, (bogie_centre - axle, side * 1.0, 0.0), w, (0.0, side * 1.0, 0.0), (1.0e7, 5.0e6, 1.2e6), (0.0, 0.0, 1.0e4)))
            vertical.append(((bodies[carbody][0]["z"], 1.0), (bodies[carbody][0]["pitch"], -(centre - bogie_centre))))
            lateral.append(((bodies[carbody][0]["y"], 1.0), (bodies[carbody][0]["yaw"], centre - bogie_centre)))
    K, C = np.zeros((n, n)), np.zeros((n, n))
    for upper, p_up, lower, p_lo, k, c in springs:
        delta = point_rows(bodies[upper][0], *p_up, n) - point_rows(bodies[lower][0], *p_lo, n)
        for direction in range(3):
            K += k[direction] * np.outer(delta[direction], delta[direction])
            C += c[direction] * np.outer(delta[direction], delta[direction])
    mass = np.array(masses)
    gravity = np.zeros(n)
    for dofs, _ in bodies:
        gravity[dofs["z"]] = mass[dofs["z"]] * G
    order = sorted(wheelsets, key=lambda w: -bodies[w][1])  # front (largest x) first
    x_first = bodies[order[0]][1]
    dofs = np.array([[bodies[w][0].get(name, -1) for name in ("y", "z", "roll", "yaw")] for w in order])
    offsets = np.array([x_first - bodies[w][1] for w in order])
    return Vehicle3D(mass, scipy.sparse.csr_matrix(K), scipy.sparse.csr_matrix(C), gravity, offsets, dofs, np.full(len(order), B0), np.full(len(order), R0), tuple(vertical), tuple(lateral))


def single_wheelset(k_y=0.0, k_psi=0.0, c_z=0.0, c_roll=0.0, c_y=0.0, load=100e3, lateral_force=0.0, yaw=True) -> Vehicle3D:
    """One wheelset (y, z, roll[, yaw]) on springs k_y [N/m], k_psi [N m/rad] and dampers to a frame
    moving with it, carrying `load` [N] down and `lateral_force` [N] to the right."""
    names = ("y", "z", "roll", "yaw") if yaw else ("y", "z", "roll")
    mass = np.array([1500.0, 1500.0, 800.0, 700.0][: len(names)])
    K = np.diag([k_y, 0.0, 0.0, k_psi][: len(names)])
    C = np.diag([c_y, c_z, c_roll, 0.0][: len(names)])
    gravity = np.array([lateral_force, load, 0.0, 0.0][: len(names)])
    dofs = np.array([[0, 1, 2, 3 if yaw else -1]])
    return Vehicle3D(mass, scipy.sparse.csr_matrix(K), scipy.sparse.csr_matrix(C), gravity, np.zeros(1), dofs, np.array([B0]), np.array([R0]))


def offset_state(vehicle: Vehicle3D, contact, y: float, conicity: float):
    """The static state shifted laterally by y [m], rolled by -lambda y / b0 (both treads keep their load)."""
    u = static_state_3d(vehicle, contact)
    u[vehicle.wheelset_dofs[:, 0]] += y
    u[vehicle.wheelset_dofs[:, 2]] -= conicity * y / B0
    return u, np.zeros_like(u)


# --- 1. the vertical-plane special case ----------------------------------------------------------


def test_vertical_plane_crossing_is_the_3d_kernel_without_lateral_freedoms():
    """Sprung masses on unsprung wheels, tread contact only, on a vertical-only 25 m bridge (3
    modes): eurocheck.ttbi.simulate.crossing is crossing3d on the vehicle with its lateral, roll
    and yaw freedoms absent (from_vertical, each wheel a wheelset of two wheels on flat treads with
    half the Hertz constant, so that the same approach gives half the force): its wheel forces are
    the two wheels' sums and its deck and carbody outputs crossing3d's, to the bit, and every
    lateral output of crossing3d is exactly zero."""
    bridge = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    offsets = np.array([0.0, 3.0, 20.0, 23.0, 40.0, 43.0])
    vehicle = sprung_mass_train("test", 17_000.0, 1.2e6, 2e4, 1800.0, offsets)
    vertical = crossing(bridge, vehicle, 90.0, [12.5, 6.0], approach=20.0)
    u = static_state(vehicle, False)  # the vertical model's start (crossing3d's own seats the wheels by Newton: round-off apart)
    result = crossing3d(Bridge3D.from_modal(bridge), from_vertical(vehicle, B0, WHEEL_RADIUS), flat_contact(C_H / 2, WHEEL_RADIUS), 90.0, [12.5, 6.0],
                        approach=20.0, time_step=vertical.time_step, initial_state=(u, np.zeros_like(u)))  # fmt: skip
    assert np.array_equal(vertical.wheel_forces, result.Q[0::2] + result.Q[1::2])
    assert np.array_equal(result.Q[0::2], result.Q[1::2])
    assert np.array_equal(vertical.deck_acceleration, result.deck_vertical_acceleration)
    assert np.array_equal(vertical.deck_displacement, result.deck_vertical)
    assert np.array_equal(vertical.carbody_acceleration, result.carbody_vertical)
    assert np.abs(vertical.deck_acceleration).max() > 0.1 and vertical.carbody_acceleration.shape[0] == offsets.size
    for lateral in (result.Y, result.wheelset_offset, result.deck_lateral, result.deck_lateral_acceleration, result.carbody_lateral):
        assert not np.any(lateral)


@pytest.mark.parametrize(
    "rigid, deck_acceleration, wheel_force_range, carbody_acceleration",
    [
        (False, (0.5168353714778751, 0.46335141292859905), (229166.3966174226, 132125.31818527452), 1.4790972057546228),
        (True, (0.5000812233992548, 0.4631167178210406), (228362.17204576902, 133701.67030047363), 1.4760428417300366),
    ],
)
def test_vertical_plane_crossing_keeps_the_vertical_kernels_numbers(rigid, deck_acceleration, wheel_force_range, carbody_acceleration):
    """The vertical-plane crossing on rigid rails, Hertz and rigid contact, through the 3D kernel
    gives the numbers of the vertical-plane kernel it replaced (`_kernel.integrate`, removed after
    commit eac4c72, which computed the values below) within 1e-12: two sprung masses of 17 t on
    1.8 t wheels, the D5.1 25 m bridge's 3 modes, a D5.1 alert-limit realisation (seed 1), 90 m/s.
    The two kernels differ only in the order of their sums (round-off, 1e-13 of the largest force)."""
    bridge = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    vehicle = sprung_mass_train("test", 17_000.0, 1.2e6, 2e4, 1800.0, np.array([0.0, 3.0, 20.0, 23.0]))
    (profile,), _, _ = profiles("d51-alert-limit", 1, 1, -20.0, 75.0)
    result = crossing(bridge, vehicle, 90.0, [12.5, 6.0], profile, approach=20.0, rigid=rigid)
    assert np.abs(result.deck_acceleration).max(axis=1) == pytest.approx(deck_acceleration, rel=1e-12)
    assert (result.wheel_forces.max(), result.wheel_forces.min()) == pytest.approx(wheel_force_range, rel=1e-12)
    assert np.abs(result.carbody_acceleration).max() == pytest.approx(carbody_acceleration, rel=1e-12)
    assert result.time.size == (1957 if rigid else 2193) and not result.lift_off_steps.any()


@pytest.mark.parametrize(
    "track, deck_acceleration, wheel_force_range, carbody_acceleration",
    [
        (ballastless_d51, (0.4990788612252072, 0.5058938810823672), (245173.97461099946, 113315.85413865646), 1.3531760537747195),
        (ballasted_zhai, (0.5827608679737439, 0.5173516284635461), (239044.32251765506, 121516.56845165273), 1.3211317952201986),
    ],
    ids=["ballastless", "ballasted"],
)
def test_vertical_plane_crossing_on_a_track_keeps_the_vertical_track_kernels_numbers(track, deck_acceleration, wheel_force_range, carbody_acceleration):
    """On the D5.1 slab track and the Zhai ballasted track the vertical-plane crossing, now the
    two-rail track kernel with the lateral rows at rest and each rail half the track's values,
    gives the numbers of the vertical track kernel it replaced (`_track_kernel.integrate_track`,
    removed after commit eac4c72, which computed the values below, its whole-track rail on the
    same supports) within 1e-12: two sprung masses of 17 t on 1.8 t wheels, the D5.1 25 m
    bridge's 3 modes, a D5.1 alert-limit realisation (seed 1), 90 m/s, 30 m approaches. The two
    kernels differ in the order of their sums (5e-14 of the largest force)."""
    bridge = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    vehicle = sprung_mass_train("test", 17_000.0, 1.2e6, 2e4, 1800.0, np.array([0.0, 3.0, 20.0, 23.0]))
    (profile,), _, _ = profiles("d51-alert-limit", 1, 1, -30.0, 120.0)
    result = crossing(bridge, vehicle, 90.0, [12.5, 6.0], profile, 30.0, track=track())
    assert np.abs(result.deck_acceleration).max(axis=1) == pytest.approx(deck_acceleration, rel=1e-12)
    assert (result.wheel_forces.max(), result.wheel_forces.min()) == pytest.approx(wheel_force_range, rel=1e-12)
    assert np.abs(result.carbody_acceleration).max() == pytest.approx(carbody_acceleration, rel=1e-12)
    assert result.time.size == 2822 and not result.lift_off_steps.any()


@pytest.mark.parametrize("wheel_mass", [1800.0, 1.0])
def test_rigid_contacts_step_leaves_out_the_wheelsets_the_rails_hold(wheel_mass):
    """With rigid contact the 3D step rule (crossing3d.time_step_3d) takes the suspension of the
    free DOFs only, as the vertical rule does (simulate.time_step_for): a wheel of 1 kg under its
    17 t mass (1.2 MN/m) would set 0.14 ms, 3.5 times below the 0.5 ms the sprung mass allows, if
    its bounce counted; with Hertz contact the two rules agree as well."""
    bridge = continuous_bridge((25.0,), (Section(0.0, 25.0, 152e9, 33_100.0),), 0.01, n_modes=3)
    vehicle = sprung_mass_train("test", 17_000.0, 1.2e6, 2e4, wheel_mass, np.array([0.0, 3.0]))
    Q0 = np.repeat(vehicle.static_wheel_loads() / 2, 2)
    args = (from_vertical(vehicle, B0, WHEEL_RADIUS), flat_contact(C_H / 2, WHEEL_RADIUS), 90.0, Q0)
    assert time_step_3d(*args, rigid=True) == pytest.approx(time_step_for(bridge, vehicle, True), rel=1e-12)
    if wheel_mass > 100.0:
        assert time_step_3d(*args) == pytest.approx(time_step_for(bridge, vehicle, False), rel=1e-12)


def test_rigid_contact_refuses_what_it_does_not_hold():
    """Rigid contact holds wheelsets without lateral, roll and yaw freedoms on rigid rails only: a
    wheelset with a lateral freedom is refused with a TTBI3DError naming the freedoms."""
    vehicle = car_3d()
    with pytest.raises(TTBI3DError, match="lateral, roll and yaw freedoms"):
        crossing3d(no_bridge(), vehicle, flat_contact(C_H, R0), 60.0, [0.5], approach=5.0, rigid=True, duration=0.01)


# --- 2. symmetry ------------------------------------------------------------------------------------


def test_symmetric_car_on_smooth_straight_track_stays_centred():
    """A symmetric car (carbody, two bogies, four wheelsets, lateral, roll and yaw suspensions) on
    coned wheels with creep and spin on smooth straight track over a symmetric bridge (bending,
    torsion and lateral modes): every lateral output is zero to round-off, the lateral forces of
    the two wheels of a wheelset cancel, while the deck deflects vertically (symmetry: no lateral
    cause)."""
    conicity, k23, mu = 0.05, 0.3, 0.3
    contact = conical_contact(conicity, R0, C_H, K_CREEP, K_CREEP, k23=k23, k33=1e-3, mu=mu)
    result = crossing3d(symmetric_bridge(), car_3d(), contact, 60.0, [12.5], approach=10.0)
    Q = result.static_Q.mean()
    assert np.abs(result.deck_vertical).max() > 1e-4
    assert np.abs(result.wheelset_offset).max() < 1e-15
    assert np.abs(result.deck_lateral).max() < 1e-15
    assert np.abs(result.carbody_lateral).max() < 1e-12
    assert np.abs(result.Y[0::2] + result.Y[1::2]).max() < 1e-9 * Q
    # the centred right wheel: normal force at gamma = atan(lambda) and the spin creep force
    # f23 sin(gamma) / r0 (Shen-Hedrick-Elkins factor at eps = k23 sin(gamma) / (r0 mu)), both inwards
    gamma = np.arctan(conicity)
    eps = k23 * np.sin(gamma) / (R0 * mu)
    spin = k23 * np.sin(gamma) / R0 * (1 - eps / 3 + eps**2 / 27)
    nadal = (np.sin(gamma) + spin * np.cos(gamma)) / (np.cos(gamma) - spin * np.sin(gamma))
    assert result.Y[1::2] / result.Q[1::2] == pytest.approx(np.full(result.Q[1::2].shape, nadal), rel=1e-9)
    assert not np.any(result.flange_steps) and not np.any(result.lift_off_steps)


# --- 3. Klingel ----------------------------------------------------------------------------------------


def zero_crossings(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    i = np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]
    return x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i])


def test_free_wheelset_rolls_with_klingels_wavelength():
    """A free wheelset (no suspension) on a pure cone, creep forces large against its inertia
    (f = 5 MN, 5 m/s), started 1 mm off centre: its lateral motion is Klingel's kinematic
    oscillation, wavelength 2 pi sqrt(r0 b0 / lambda) (Klingel 1883; Iwnicki (ed., 2006),
    Handbook of Railway Vehicle Dynamics, ch. 7, eq. of the kinematic oscillation) within 1 %.
    (The roll rate's share of the lateral creepage, -r0 phi', lengthens it by sqrt(1 + lambda r0 / b0):
    0.6 % at lambda = 0.02, which the test also checks to 1e-4.)"""
    conicity, speed = 0.02, 5.0
    contact = conical_contact(conicity, R0, C_H, K_CREEP, K_CREEP, mu=1e6)
    vehicle = single_wheelset()
    klingel = 2 * np.pi * np.sqrt(R0 * B0 / conicity)
    result = crossing3d(no_bridge(), vehicle, contact, speed, [], approach=500.0, duration=3.2 * klingel / speed, initial_state=offset_state(vehicle, contact, 1e-3, conicity))
    crossings = zero_crossings(speed * result.time, result.wheelset_offset[0])
    wavelength = 2 * np.mean(np.diff(crossings))
    assert crossings.size >= 5
    assert wavelength == pytest.approx(klingel, rel=0.01)
    assert wavelength == pytest.approx(klingel * np.sqrt(1 + conicity * R0 / B0), rel=1e-4)


def test_wheelset_rolls_along_a_track_laid_at_an_angle():
    """Both rails laid at a constant small angle alpha = 1e-3 rad (lateral irregularities
    y = alpha x): a free coned wheelset started on the track centre line with its heading alpha
    and lateral velocity V alpha rolls along it without creep (xi_y = y'/V - psi = 0: the rail's
    convective V dy/dx is not a slip; Knothe & Stichel (2017), ch. 9, ground-frame creepages) and
    stays centred within 1 nm; its wheel forces stay the static ones."""
    conicity, speed, alpha = 0.02, 20.0, 1e-3
    contact = conical_contact(conicity, R0, C_H, K_CREEP, K_CREEP, mu=0.3)
    vehicle = single_wheelset()
    x = np.arange(-520.0, 0.0, 0.5)
    track = RailIrregularities(float(x[0]), 0.5, np.zeros_like(x), np.zeros_like(x), alpha * x, alpha * x)
    u, ud = offset_state(vehicle, contact, 0.0, conicity)
    u[0], u[3], ud[0] = alpha * -500.0, alpha, speed * alpha
    result = crossing3d(no_bridge(), vehicle, contact, speed, [], track, approach=500.0, duration=2.0, initial_state=(u, ud))
    assert np.abs(result.wheelset_offset).max() < 1e-9
    assert result.Q == pytest.approx(np.broadcast_to(result.static_Q[:, None], result.Q.shape), rel=1e-9)


# --- 4. critical speed of a suspended wheelset ------------------------------------------------------


def linearised_wheelset(vehicle: Vehicle3D, conicity: float, N0: float, speed: float) -> np.ndarray:
    """State matrix (8 x 8: y, z, roll, yaw and their rates) of one coned wheelset on its springs,
    linear creep f11 = f22 (no spin), linearised by hand about the centred state with the wheel
    loads N0: normal forces dN = k_n cos(gamma) dd (Hertz, k_n = 1.5 C_H^(2/3) N0^(1/3)), the
    creepages of Wickens (1965) / Knothe & Stichel (2017), Rail Vehicle Dynamics, ch. 9
    (xi_x = -+ lambda y / r0 -+ b0 psi' / V, xi_y = (y' - V psi - r0 phi') / (V cos gamma)),
    with the roll moments of the contact forces about the wheelset centre."""
    g = np.arctan(conicity)
    c, s = np.cos(g), np.sin(g)
    kn = 1.5 * C_H ** (2 / 3) * N0 ** (1 / 3) * c
    f = K_CREEP * N0 ** (2 / 3)
    V = speed
    dN_R, dN_L = kn * np.array([conicity, 1.0, B0, 0.0]), kn * np.array([-conicity, 1.0, -B0, 0.0])  # per (y, z, roll, yaw)
    Ft_x, Ft_v = np.array([0.0, 0.0, 0.0, f / c]), np.array([-f / (V * c), 0.0, f * R0 / (V * c), 0.0])  # each wheel's F_t
    dN_diff = dN_R - dN_L
    forces = [  # (on displacements, on rates) of each generalised force
        (-dN_diff * s + 2 * Ft_x * c, 2 * Ft_v * c),
        (-(dN_R + dN_L) * c, np.zeros(4)),
        (-B0 * c * dN_diff - 2 * B0 * s * Ft_x - R0 * (-dN_diff * s + 2 * Ft_x * c) + np.array([2 * conicity * N0 * s, 0, 0, 0]), -2 * B0 * s * Ft_v - 2 * R0 * c * Ft_v),
        (np.array([-2 * f * B0 * conicity / R0, 0, 0, 0]), np.array([0, 0, 0, -2 * f * B0**2 / V])),
    ]
    K, C, m = vehicle.stiffness.toarray(), vehicle.damping.toarray(), vehicle.mass
    A = np.zeros((8, 8))
    A[:4, 4:] = np.eye(4)
    for i, (on_x, on_v) in enumerate(forces):
        A[4 + i, :4] = (on_x - K[i]) / m[i]
        A[4 + i, 4:] = (on_v - C[i]) / m[i]
    return A


def hunting_growth(A: np.ndarray) -> float:
    """Largest real part among the eigenvalues below 40 Hz (the contact's bounce and roll lie above 200 Hz) [1/s]."""
    eigenvalues = scipy.linalg.eigvals(A)
    return float(eigenvalues[np.abs(eigenvalues.imag) < 2 * np.pi * 40].real.max())


def wickens_critical_speed(m, I, k_y, k_psi, f, conicity, r0, b0):
    """Critical speed [m/s] of Wickens' two-DOF wheelset (sway and yaw, lateral and yaw springs,
    f11 = f22 = f, no gravitational stiffness, no roll): m y'' + 2f/V y' - 2f psi + k_y y = 0,
    I psi'' + 2f b0^2/V psi' + 2f b0 lambda/r0 y + k_psi psi = 0 (Wickens 1965; Knothe & Stichel
    (2017), ch. 9). Closed form from the Hurwitz condition a3 a2 a1 = a1^2 a4 + a3^2 a0 of its quartic."""
    inertia, stiffness = m * b0**2 + I, k_psi + k_y * b0**2
    a0 = k_y * k_psi + 4 * f**2 * b0 * conicity / r0
    a2_boundary = (stiffness**2 * m * I + inertia**2 * a0) / (inertia * stiffness)
    return 2 * f * b0 / np.sqrt(a2_boundary - m * k_psi - k_y * I)


def test_suspended_wheelset_critical_speed_matches_the_eigenvalues():
    """A coned wheelset (lambda = 0.05) on lateral and yaw springs (1 MN/m, 1 MN m/rad) to a frame
    at constant speed, linear creep: the speed where a 1 mm perturbation stops decaying (rms over 1-1.5 s against 0.5-1 s), by bisection
    on the time-domain kernel, equals the speed where the linearised 8 x 8 state matrix's hunting
    eigenvalue crosses the imaginary axis (scipy.linalg.eig, Brent's root) within 2 % (issue 10:
    two independent routes; Wickens (1965) for the linear model), and Wickens' closed form for the
    wheelset without roll within 3 %."""
    conicity = 0.05
    contact = conical_contact(conicity, R0, C_H, K_CREEP, K_CREEP, mu=1e9)
    vehicle = single_wheelset(k_y=1e6, k_psi=1e6, c_z=2e4, c_roll=1e4)
    N0 = static_wheel_loads(vehicle, contact, static_state_3d(vehicle, contact))[0]
    v_eigen = scipy.optimize.brentq(lambda v: hunting_growth(linearised_wheelset(vehicle, conicity, N0, v)), 30.0, 200.0)

    def grows(speed):
        # 1 um: the motion stays small (linear) over 1.5 s even at the bracket's top, growing at 5.7 1/s
        result = crossing3d(no_bridge(), vehicle, contact, speed, [], approach=500.0, duration=1.5, initial_state=offset_state(vehicle, contact, 1e-6, conicity))
        y, t = result.wheelset_offset[0], result.time
        return np.sqrt(np.mean(y[t > 1.0] ** 2)) > np.sqrt(np.mean(y[(t > 0.5) & (t <= 1.0)] ** 2))

    low, high = 50.0, 120.0
    assert grows(high) and not grows(low)
    for _ in range(11):
        middle = 0.5 * (low + high)
        low, high = (low, middle) if grows(middle) else (middle, high)
    assert 0.5 * (low + high) == pytest.approx(v_eigen, rel=0.02)
    # Wickens' closed form leaves out the roll (the -r0 phi' creepage and the roll moments of the
    # creep forces, of relative order lambda r0 / b0 = 3 %): within 3 %
    v_wickens = wickens_critical_speed(1500.0, 700.0, 1e6, 1e6, K_CREEP * N0 ** (2 / 3), conicity, R0, B0)
    assert 0.5 * (low + high) == pytest.approx(v_wickens, rel=0.03)


# --- 5. flange contact ---------------------------------------------------------------------------------


def test_flange_contact_statics():
    """A frictionless wheelset (lambda = 0.05, 70 degree flange, 6 mm flangeway clearance) loaded by
    100 kN and pushed right by 40 kN against the flange, on dampers: its steady Q and Y per wheel
    are those of the static force balance of the contact angles (three equations of equilibrium in
    y, z, roll, solved by scipy.optimize.fsolve with the same Hertz law) within 1e-6; Y_L + Y_R
    equals the push and Q_L + Q_R the load; the left wheel (tread only) has Y/Q = -tan(gamma) = -lambda,
    and the right wheel's Y/Q lies between the tread's lambda and the flange's tan(70 degrees)."""
    conicity, beta, gap, push, load = 0.05, np.radians(70.0), 0.006, 40e3, 100e3
    contact = conical_contact(conicity, R0, C_H, 0.0, 0.0, mu=0.0, flange_angle=beta, clearance=gap)
    vehicle = single_wheelset(c_y=2e6, c_z=2e6, c_roll=1e6, load=load, lateral_force=push, yaw=False)
    start = offset_state(vehicle, contact, gap, conicity)
    result = crossing3d(no_bridge(), vehicle, contact, 1.0, [], approach=500.0, duration=0.3, initial_state=start)

    def points(y, z, roll):
        for side, sign in ((0, -1.0), (1, 1.0)):
            yy = sign * y
            for e, g, r in ((conicity * yy, sign * np.arctan(conicity), R0 + conicity * yy), (conicity * gap + np.tan(beta) * (yy - gap), sign * beta, R0 + conicity * gap + np.tan(beta) * (yy - gap))):
                yield side, sign * B0, g, C_H * max((z + sign * B0 * roll + e) * np.cos(g), 0.0) ** 1.5, r

    def residual(x):
        total = np.array([push, load, 0.0])
        for _, s, g, N, r in points(*x):
            total += [-N * np.sin(g), -N * np.cos(g), -s * N * np.cos(g) + r * N * np.sin(g)]
        return total / 1e4

    equilibrium = scipy.optimize.fsolve(residual, start[0][:3], xtol=1e-13)
    Q, Y = np.zeros(2), np.zeros(2)
    for side, _, g, N, _ in points(*equilibrium):
        Q[side] += N * np.cos(g)
        Y[side] += N * np.sin(g)
    assert result.Q[:, -1] == pytest.approx(Q, rel=1e-6)
    assert result.Y[:, -1] == pytest.approx(Y, rel=1e-6)
    assert result.Y[:, -1].sum() == pytest.approx(push, rel=1e-9)
    assert result.Q[:, -1].sum() == pytest.approx(load, rel=1e-9)
    assert result.Y[0, -1] / result.Q[0, -1] == pytest.approx(-conicity, rel=1e-9)
    assert conicity < result.Y[1, -1] / result.Q[1, -1] < np.tan(beta)
    assert result.flange_steps[1] > 0 and result.flange_steps[0] == 0


# --- the time step --------------------------------------------------------------------------------------


def test_creep_damping_sets_a_stable_time_step_at_low_speed():
    """At 1 m/s the creep terms are damping rates c/m of 2 f22 / (V m) = 6700 1/s on the wheelset's
    sway and 2 f11 b0^2 / (V I_z) = 8000 1/s on its yaw; Zhai's explicit velocity update
    (Adams-Bashforth 2 on v' = -(c/m) v) is stable for c dt / m < 1. The rule's step (a quarter of
    m/c here, below the contact's limit) runs; 1.6 m/c diverges and says so."""
    conicity = 0.02
    contact = conical_contact(conicity, R0, C_H, K_CREEP, K_CREEP, mu=1e6)
    vehicle = single_wheelset()
    start = offset_state(vehicle, contact, 1e-3, conicity)
    f = K_CREEP * 50e3 ** (2 / 3)
    rate = max(2 * f / (1.0 * vehicle.mass[0]), 2 * f * B0**2 / (1.0 * vehicle.mass[3]))
    dt = time_step_3d(vehicle, contact, 1.0, np.full(2, 50e3))
    assert dt == pytest.approx(0.25 / rate, rel=0.05)
    stable = crossing3d(no_bridge(), vehicle, contact, 1.0, [], approach=500.0, duration=0.5, initial_state=start)
    assert np.abs(stable.wheelset_offset).max() < 1.01e-3
    with pytest.raises(TTBI3DError, match="diverged"):
        crossing3d(no_bridge(), vehicle, contact, 1.0, [], approach=500.0, duration=0.5, initial_state=start, time_step=1.6 / rate)


def pushed_wheelset_on_a_sine_deck(speed: float, approach: float, zeta: float, track=None):
    """The frictionless wheelset pushed right against its flange (40 kN, 100 kN load) from
    `approach` before a 25 m span with one vertical and one lateral sine mode (10 and 12 Hz,
    damping `zeta`) until it is at midspan, on rigid rails or on `track` (a TrackModel): the
    deck's (lateral, vertical) deflection at midspan then, and their static modal responses, the
    push times phi_l(L/2)^2 / omega_l^2 and the load times phi_v(L/2)^2 / omega_v^2
    (mass-normalised modes)."""
    conicity, beta, gap, push, load, L, mass = 0.05, np.radians(70.0), 0.006, 40e3, 100e3, 25.0, 15e3
    contact = conical_contact(conicity, R0, C_H, 0.0, 0.0, mu=0.0, flange_angle=beta, clearance=gap)
    vehicle = single_wheelset(c_y=2e6, c_z=2e6, c_roll=1e6, load=load, lateral_force=push, yaw=False)
    x = np.linspace(0.0, L, 41)
    s = np.sin(np.pi * x / L) / np.sqrt(mass * L / 2)
    zero = np.zeros_like(s)
    rows = [np.array(r) for r in ([s, zero], [s, zero], [zero, s], [zero, s])]
    omega = 2 * np.pi * np.array([10.0, 12.0])
    deck = Bridge3D(omega, np.full(2, zeta), x, np.ascontiguousarray([spline_pieces(x, r).coefficients.transpose(1, 2, 0) for r in rows]), L, True)
    result = crossing3d(deck, vehicle, contact, speed, [L / 2], approach=approach, duration=(approach + L / 2) / speed,
                        initial_state=offset_state(vehicle, contact, gap + 3e-5, conicity), track=track)  # fmt: skip
    peak = (1 / np.sqrt(mass * L / 2)) ** 2
    return (result.deck_lateral[0, -1], result.deck_vertical[0, -1]), (push * peak / omega[1] ** 2, load * peak / omega[0] ** 2)


def test_lateral_wheel_forces_load_the_bridge_laterally():
    """The frictionless wheelset pushed right against its flange (40 kN, 100 kN load) crawling at
    2 m/s over a 25 m span with one vertical and one lateral sine mode (10 and 12 Hz): at midspan
    the deck's lateral and vertical deflections are the static modal responses
    (pushed_wheelset_on_a_sine_deck; quasi-static: the crossing takes 150 periods) within 1 %,
    lateral to the right (the push's sign)."""
    deflection, static = pushed_wheelset_on_a_sine_deck(2.0, 1.0, 0.02)
    assert deflection == pytest.approx(static, rel=0.01)
