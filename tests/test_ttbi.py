"""The coupled train-track-bridge solver (analysis.method = "ttbi"), validated against the moving-load
solver, an independent integration, statics and the irregularity PSDs."""

import numpy as np
import pytest
import scipy.signal
from scipy.integrate import solve_ivp

from eurocheck.bridges.continuous import Section, continuous_bridge
from eurocheck.solver import modal_moving_load
from eurocheck.trains.hslm import HSLM_A_NAMES, HSLM_A_TABLE
from eurocheck.ttbi import irregularity
from eurocheck.ttbi.simulate import crossing
from eurocheck.ttbi.vehicles import G, hslm_vehicle_train, sprung_mass_train

L, EI, MASS = 25.0, 152e9, 33_100.0


@pytest.fixture(scope="module")
def bridge():
    return continuous_bridge((L,), (Section(0.0, L, EI, MASS),), 0.01, n_modes=3)


@pytest.mark.parametrize("name", HSLM_A_NAMES)
def test_hslm_vehicles_carry_the_hslm_axle_loads(name):
    """EN 1991-2 Annex E Table E.1: every axle of HSLM-A carries P; the D5.1 vehicles (seed 002,
    Tables 6-10) at rest on rigid rail reproduce it within 0.1 %; their lowest (carbody) modes lie
    at 0.6-1.2 Hz and their highest (bogie) modes at 5-10 Hz (plausibility, shared/domain/models.md)."""
    import scipy.linalg

    vehicle = hslm_vehicle_train(name)
    P = HSLM_A_TABLE[name][3] * 1e3
    assert vehicle.static_wheel_loads() == pytest.approx(np.full(len(vehicle.wheels), P), rel=1e-3)
    mass, K, _ = vehicle.matrices()
    wheels = vehicle.dof_index()[0][list(vehicle.wheels)]
    free = np.setdiff1d(np.arange(mass.size), wheels)
    f = np.sqrt(scipy.linalg.eigh(K[np.ix_(free, free)], np.diag(mass[free]), eigvals_only=True)) / (2 * np.pi)
    assert 0.6 < f.min() < 1.2
    assert 5.0 < f.max() < 10.0


def test_a_train_at_rest_on_level_track_keeps_its_static_wheel_loads(bridge):
    """On the rigid, level approach every wheel force stays Q0 (the vehicles start in equilibrium)."""
    vehicle = hslm_vehicle_train("HSLM-A3")
    result = crossing(bridge, vehicle, 50.0, [L / 2], approach=60.0)
    before = result.time < 60.0 / 50.0 - 1e-9  # the first wheel has not reached the deck
    assert np.abs(result.wheel_forces[:, before] / result.static_wheel_loads[:, None] - 1).max() < 1e-9


def test_soft_suspension_and_rigid_contact_reduce_to_moving_loads(bridge):
    """Sprung masses on very soft springs (0.05 Hz) and massless wheels in rigid contact press on the
    deck with their weight alone: the deck maxima agree with the exact moving-load solver within
    0.5 % (acceleration) and 0.2 % (displacement) over resonant and off-resonant speeds."""
    offsets = np.array([0.0, 3.0, 20.0, 23.0, 40.0, 43.0])
    m = 17_000.0
    vehicle = sprung_mass_train("soft", m, m * (2 * np.pi * 0.05) ** 2, 0.0, 0.0, offsets)
    speeds = np.array([150.0, 270.0, 380.0]) / 3.6
    moving = modal_moving_load.sweep(bridge, vehicle.axle_train(), speeds, [L / 2])
    for i, v in enumerate(speeds):
        coupled = crossing(bridge, vehicle, v, [L / 2], approach=10.0, rigid=True, time_step=5e-5)
        assert np.abs(coupled.deck_acceleration).max() == pytest.approx(moving.acceleration_max[i, 0], rel=5e-3)
        assert np.abs(coupled.deck_displacement).max() == pytest.approx(moving.displacement_max[i, 0], rel=2e-3)
    assert vehicle.static_wheel_loads() == pytest.approx(np.full(6, m * G), rel=1e-5)  # and a 1e-6 wheel


def test_single_sprung_mass_matches_an_independent_integration(bridge):
    """One sprung mass (Yang & Yau 1997 type: 5.75 t on 1.6 MN/m) on a massless wheel in rigid
    contact, against DOP853 on the same equations written independently: deck and sprung-mass
    responses within 0.2 % of their maxima."""
    m, k, c, v = 5750.0, 1.6e6, 2e4, 100 / 3.6
    vehicle = sprung_mass_train("one", m, k, c, 0.0, [0.0])
    approach = 5.0
    result = crossing(bridge, vehicle, v, [L / 2], approach=approach, rigid=True, time_step=1e-4, out_every=10)
    omega, zeta = bridge.angular_frequencies, bridge.damping_ratios
    z0 = m * G / k  # static spring compression with the wheel on rigid level ground

    def rhs(t, y):
        q, qd, z, zd = y[:3], y[3:6], y[6], y[7]
        x = -approach + v * t
        on = 0.0 <= x <= L
        phi = bridge.mode_shapes(np.array([x]))[0] if on else np.zeros(3)
        dphi = bridge.shapes.values(np.array([x]), derivative=1)[0] if on else np.zeros(3)
        w, wd = phi @ q, phi @ qd + v * (dphi @ q)
        spring = k * (z - w) + c * (zd - wd)
        qdd = -2 * zeta * omega * qd - omega**2 * q + spring * phi
        return np.concatenate([qd, qdd, [zd, G - spring / m]])

    y0 = np.zeros(8)
    y0[6] = z0
    sol = solve_ivp(rhs, (0.0, result.time[-1]), y0, method="DOP853", rtol=1e-10, atol=1e-13, t_eval=result.time, max_step=2e-3)
    reference = bridge.mode_shapes(np.array([L / 2]))[0] @ sol.y[:3]
    assert np.abs(result.deck_displacement[0] - reference).max() < 2e-3 * np.abs(reference).max()
    sprung_acc = np.gradient(sol.y[7], sol.t)
    assert np.abs(result.carbody_acceleration[0] - sprung_acc).max() < 2e-3 * np.abs(sprung_acc).max() + 1e-4


def test_halving_the_time_step_moves_no_maximum_by_more_than_half_a_percent(bridge):
    vehicle = hslm_vehicle_train("HSLM-A3")
    x = np.arange(-60.0, L + 60.0 + vehicle.length + 1, 0.05)
    profile = irregularity.realisation(irregularity.PROFILE_CLASSES["d51-alert-limit"], x, 7)
    from eurocheck.ttbi.simulate import faded_profile

    prof = faded_profile(x, profile)
    coarse = crossing(bridge, vehicle, 390 / 3.6, [L / 2], prof, approach=60.0)
    fine = crossing(bridge, vehicle, 390 / 3.6, [L / 2], prof, approach=60.0, time_step=coarse.time_step / 2)
    assert np.abs(fine.deck_acceleration).max() == pytest.approx(np.abs(coarse.deck_acceleration).max(), rel=5e-3)
    assert fine.wheel_forces.min() == pytest.approx(coarse.wheel_forces.min(), rel=5e-3)


def test_irregularity_realisation_follows_its_psd():
    """A 6 km realisation of the D5.1 alert-limit class (German PSD, A_v = 6.0e-7, seed 002): its Welch
    PSD (scipy.signal) within 15 % of S_v on average over 5-100 m wavelengths, and its D1 sigma within
    10 % of the PSD integral 1.20 mm (D5.1 quotes 1.25 mm for the alert limit)."""
    cls = irregularity.PROFILE_CLASSES["d51-alert-limit"]
    x = np.arange(0.0, 6000.0, 0.1)
    r = irregularity.realisation(cls, x, 3)
    f, Pxx = scipy.signal.welch(r, fs=10.0, nperseg=8192)  # one-sided, per cycle/m
    Omega = 2 * np.pi * f
    band = (Omega > 2 * np.pi / 100) & (Omega < 2 * np.pi / 5)
    ratio = (Pxx[band] / (2 * np.pi)) / irregularity.psd(cls, Omega[band])
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.15)
    assert irregularity.band_sigma_expected(cls) == pytest.approx(1.20e-3, rel=0.01)
    assert irregularity.band_sigma(x, r) == pytest.approx(irregularity.band_sigma_expected(cls), rel=0.10)
    again = irregularity.realisation(cls, x[:100], 3)
    assert np.array_equal(again, r[:100])  # reproducible from the seed


def test_static_rail_deflection_on_discrete_supports():
    """The rail on the Zhai ballasted supports (springs in series every 0.6 m) under a wheel load,
    against an independent Euler-Bernoulli FE model (Przemieniecki elements, 10 per bay, springs at
    the supports): within 0.5 % above a support, 2 % halfway between two (one cubic per bay has no
    kink under the load). And near the Winkler beam
    w0 = Q beta / (2 k_f), beta = (k_f / 4 EI)^(1/4), k_f = k / s (Hetenyi 1946): within 15 %
    (the supports are discrete: beta s = 0.69)."""
    import scipy.linalg

    from eurocheck.bridges.fe_beam import BeamMesh, assemble, unit_load_vector
    from eurocheck.ttbi.track import ballasted_zhai, mesh
    from eurocheck.ttbi.track3d import R_Z_LEFT, rail_at, static_track_3d, track_3d

    model = ballasted_zhai()
    s = model.spacing
    track = mesh(model, -30.0, 30.0, 1.0)
    k = 1.0 / (1.0 / model.k1 + 1.0 / model.k2 + 1.0 / model.k3)
    Q = 100e3
    per_bay = 10
    x = np.linspace(track.x[0], track.x[-1], (track.n - 1) * per_bay + 1)
    fe = BeamMesh(x, np.full(x.size - 1, model.rail_bending_stiffness), np.ones(x.size - 1), np.array([], dtype=int))
    K, _, free = assemble(fe)
    support_dofs = 2 * np.arange(0, x.size, per_bay)
    K[support_dofs, support_dofs] += k
    for at in (0.0, s / 2):
        two_rails = track_3d(model, -30.0, 30.0, 1.0)
        w, theta = static_track_3d(two_rails, np.array([at]), np.array([Q / 2, Q / 2]), np.zeros(2))
        ours = rail_at(two_rails, w, theta, R_Z_LEFT, at)
        reference = Q * (unit_load_vector(fe, at) @ scipy.linalg.solve(K, unit_load_vector(fe, at)))
        assert ours == pytest.approx(reference, rel=5e-3 if at == 0.0 else 2e-2)
        k_f = k / s
        beta = (k_f / (4 * model.rail_bending_stiffness)) ** 0.25
        assert ours == pytest.approx(Q * beta / (2 * k_f), rel=0.15)


def test_vehicle_at_rest_on_a_layered_track_keeps_its_static_loads(bridge):
    """A sprung mass on its wheel standing on the ballasted track (Zhai parameters), started in the
    static state of vehicle and track: after 0.5 s at 1 mm/s its wheel force is still Q0 within 1e-6."""
    from eurocheck.ttbi.track import ballasted_zhai

    vehicle = sprung_mass_train("at rest", 8000.0, 1.0e6, 1.0e4, 1000.0, [0.0])
    result = crossing(bridge, vehicle, 1e-3, [L / 2], approach=30.0, track=ballasted_zhai(), duration=0.5)
    assert np.abs(result.wheel_forces[0] / result.static_wheel_loads[0] - 1).max() < 1e-6


@pytest.mark.parametrize("name", ["ballasted", "ballastless"])
def test_layered_track_maxima_converge_with_the_time_step(bridge, name):
    """Halving the automatic step moves the deck acceleration and the (20 Hz filtered) unloading by
    less than 0.5 %, the unfiltered minimum wheel force by less than 1 %."""
    from eurocheck.ttbi.processing import maxima
    from eurocheck.ttbi.track import TRACK_MODELS

    vehicle = hslm_vehicle_train("HSLM-A1")
    model = TRACK_MODELS[name]()
    coarse = crossing(bridge, vehicle, 300 / 3.6, [L / 2], approach=30.0, track=model)
    fine = crossing(bridge, vehicle, 300 / 3.6, [L / 2], approach=30.0, track=model, time_step=coarse.time_step / 2)
    a, b = maxima(coarse, L), maxima(fine, L)
    assert b.deck_acceleration.max() == pytest.approx(a.deck_acceleration.max(), rel=5e-3)
    assert b.wheel_unloading == pytest.approx(a.wheel_unloading, rel=5e-3, abs=1e-3)
    assert fine.wheel_forces.min() == pytest.approx(coarse.wheel_forces.min(), rel=1e-2)


def test_exact_modal_step_follows_the_ramp_and_step_responses_at_any_step():
    """The modal update (`modal_propagator`, `modal_step`) against the closed forms of Chopra,
    Dynamics of Structures (4th ed.), 4.3 (step force, damped: u = u_st [1 - exp(-zeta w t)
    (cos w_D t + zeta / sqrt(1 - zeta^2) sin w_D t)]) and 4.5 (step force with a linear rise over
    t_r, undamped: u = u_st (t / t_r - sin w t / (w t_r)) during the rise, u_st (1 - (sin w t -
    sin w (t - t_r)) / (w t_r)) after it), unit modal mass, at w dt from 0.01 to 50 (an explicit
    scheme is stable below w dt = 2): within 1e-9 of u_st at every step."""
    from eurocheck.ttbi._kernel import modal_propagator, modal_step

    F0 = 3.0
    for omega_dt in (0.01, 0.7, 50.0):
        dt = 1e-3
        omega = omega_dt / dt
        u_st = F0 / omega**2
        n = 400
        t = dt * np.arange(1, n + 1)
        # damped step force
        zeta = 0.05
        P = modal_propagator(np.array([omega]), np.array([zeta]), dt)
        q, qd, f = np.zeros(1), np.zeros(1), np.full(1, F0)
        ours = np.empty(n)
        for k in range(n):
            modal_step(q, qd, f, f, P)
            ours[k] = q[0]
        wd = omega * np.sqrt(1 - zeta**2)
        closed = u_st * (1 - np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t)))
        assert np.abs(ours - closed).max() < 1e-9 * u_st
        # undamped, rise over 37 steps
        P = modal_propagator(np.array([omega]), np.array([0.0]), dt)
        rise = 37
        t_r = rise * dt
        q, qd = np.zeros(1), np.zeros(1)
        for k in range(n):
            f0, f1 = F0 * min(k, rise) / rise, F0 * min(k + 1, rise) / rise
            modal_step(q, qd, np.array([f0]), np.array([f1]), P)
            ours[k] = q[0]
        during = u_st * (t / t_r - np.sin(omega * t) / (omega * t_r))
        after = u_st * (1 - (np.sin(omega * t) - np.sin(omega * (t - t_r))) / (omega * t_r))
        assert np.abs(ours - np.where(t <= t_r + 1e-12, during, after)).max() < 1e-9 * u_st


def _sine_bridge(n_modes, pieces_per_half_wave=8):
    """The simply supported span L with its analytic modes (unit modal mass), as pieces."""
    from eurocheck.bridges.modal import ModalBridge, hermite_pieces

    x = np.linspace(0.0, L, n_modes * pieces_per_half_wave + 1)
    k = np.arange(1, n_modes + 1)[:, None] * np.pi / L
    a = np.sqrt(2 / (MASS * L))
    w, t = a * np.sin(k * x), a * k * np.cos(k * x)
    shapes = hermite_pieces(x, w[:, :-1], t[:, :-1], w[:, 1:], t[:, 1:])
    f = (k[:, 0] ** 2) * np.sqrt(EI / MASS) / (2 * np.pi)
    return ModalBridge("sine", L, (L,), np.array([0.0, L]), f, np.full(n_modes, 0.01), shapes)


def test_two_hundred_modes_at_a_step_far_beyond_the_explicit_limit_match_the_exact_moving_load():
    """200 analytic modes of the 25 m span (the highest at 215 kHz), soft sprung masses on massless
    wheels in rigid contact (their weight alone on the deck), at 0.5 ms: 680 times the explicit
    stability limit 2 / omega_max of the old scheme. Against the exact moving-load solution (the
    independent piecewise-cubic modal solver) at a resonant and an off-resonant speed: the
    midspan displacement at every sample within 1e-4 of its maximum (measured 2e-5), the
    acceleration maximum within 1 % (measured 0.5-0.7 %: at this step the wheels cross the
    highest modes' half-waves (0.125 m) in 1-3 steps, so those modes' accelerations are not
    resolved in time; with 10 modes the acceleration history converges at second order)."""
    bridge = _sine_bridge(200)
    dt = 5e-4
    assert dt * bridge.angular_frequencies.max() > 600.0
    m = 17_000.0
    vehicle = sprung_mass_train("soft", m, m * (2 * np.pi * 0.05) ** 2, 0.0, 0.0, np.array([0.0, 3.0]))
    for v in (150 / 3.6, 380 / 3.6):
        lead = 20
        coupled = crossing(bridge, vehicle, v, [L / 2], approach=lead * dt * v, rigid=True, time_step=dt, out_every=1)
        exact = modal_moving_load.time_history(bridge, vehicle.axle_train(), v, np.array([L / 2]), time_step=dt)
        n = min(exact.time.size, coupled.time.size - lead)
        assert np.all(np.isfinite(coupled.deck_acceleration)) and np.all(np.isfinite(coupled.deck_displacement))
        reference = exact.displacement[:n, 0]
        assert np.abs(coupled.deck_displacement[0, lead : lead + n] - reference).max() < 1e-4 * np.abs(reference).max()
        assert np.abs(coupled.deck_acceleration).max() == pytest.approx(np.abs(exact.acceleration).max(), rel=1e-2)
