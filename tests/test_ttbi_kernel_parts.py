"""Parts of the TTBI kernels that issue 12 rearranged for speed: they must give the numbers of the
straightforward arrangement, bit for bit where only the order of independent work changed."""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg

from eurocheck.bridges.continuous import Section, continuous_bridge
from eurocheck.ttbi import _kernel, _track_kernel
from eurocheck.ttbi.simulate import crossing
from eurocheck.ttbi.track import ballastless_d51
from eurocheck.ttbi.vehicles import shinkansen_s300


def test_two_beams_in_one_elimination_equal_two_single_beams_bit_for_bit():
    """`two_beam_forces` (rail and slab eliminated in the same loops) against `beam_forces` run
    on each beam alone: the same forces and rotations, bit for bit (the arithmetic per beam is the
    same; only independent operations are interleaved)."""
    rng = np.random.default_rng(7)
    n, h = 57, 0.6
    reciprocal, upper = _track_kernel.thomas_factors(n)
    z_a, z_b = rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e-4
    moments_a, moments_b = rng.normal(size=n) * 1e3, np.zeros(n)
    EI_a, EI_b = 1.26e7, 2.45e8
    single = []
    for z, moments, EI in ((z_a, moments_a, EI_a), (z_b, moments_b, EI_b)):
        theta, force = np.zeros(n), rng.normal(size=n)
        start = force.copy()
        _track_kernel.beam_forces(z, h, EI, reciprocal, upper, moments, theta, np.zeros(n), force)
        single.append((theta, force, start))
    theta_a, theta_b = np.zeros(n), np.zeros(n)
    force_a, force_b = single[0][2].copy(), single[1][2].copy()
    _track_kernel.two_beam_forces(z_a, z_b, h, EI_a, EI_b, reciprocal, upper, moments_a, moments_b, theta_a, theta_b, np.zeros(n), np.zeros(n), force_a, force_b)
    assert np.array_equal(theta_a, single[0][0]) and np.array_equal(force_a, single[0][1])
    assert np.array_equal(theta_b, single[1][0]) and np.array_equal(force_b, single[1][1])
    assert np.abs(theta_a).max() > 0.0  # a real solve, not zeros compared with zeros


def test_beam_rotations_solve_the_condensed_system():
    """The rotations of `beam_forces` solve A theta = (h/EI) M - (6/h) d, A = tridiag(2, 8, 2)
    with 4 at the free ends, d_j = w_j-1 - w_j+1 (w_-1 = w_0, w_n = w_n-1): the system as the
    track module states it, solved here densely (scipy.linalg.solve)."""
    rng = np.random.default_rng(3)
    n, h, EI = 31, 0.588, 1.26e7
    z, moments = rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e2
    theta = np.zeros(n)
    _track_kernel.beam_forces(z, h, EI, *_track_kernel.thomas_factors(n), moments, theta, np.zeros(n), np.zeros(n))
    A = np.diag(np.full(n, 8.0)) + np.diag(np.full(n - 1, 2.0), 1) + np.diag(np.full(n - 1, 2.0), -1)
    A[0, 0] = A[-1, -1] = 4.0
    padded = np.concatenate([[z[0]], z, [z[-1]]])
    d = padded[:-2] - padded[2:]
    expected = scipy.linalg.solve(A, h / EI * moments - 6.0 / h * d)
    assert np.allclose(theta, expected, rtol=1e-12, atol=1e-15 * np.abs(expected).max())


def test_modal_propagator_matches_the_matrix_exponential_mode_by_mode():
    """The batched Taylor-and-squaring exponential against scipy.linalg.expm of each mode's
    augmented 4 x 4 matrix (see `modal_propagator`), from theta = omega dt = 1e-3 to 300 (no
    squaring to nine squarings in one batch): within 1e-12 relative."""
    omega, zeta, dt = np.array([1.0, 40.0, 700.0, 3e4, 3e5]), np.array([0.0, 0.01, 0.05, 0.02, 1.5]), 1e-3
    P = _kernel.modal_propagator(omega, zeta, dt)
    for m, (w, z) in enumerate(zip(omega, zeta)):
        A = np.zeros((4, 4))
        A[0, 1], A[1, 0], A[1, 1], A[1, 2], A[2, 3] = w * dt, -w * dt, -2 * z * w * dt, w * dt, 1.0
        E = scipy.linalg.expm(A)
        expected = [E[0, 0], E[0, 1] / w, w * E[1, 0], E[1, 1], E[0, 2] / w**2, E[0, 3] / w**2, E[1, 2] / w, E[1, 3] / w]
        scale = np.abs(expected).max()
        assert np.allclose(P[:, m], expected, rtol=1e-12, atol=1e-12 * scale), m


def test_a_vehicle_crosses_the_same_way_however_often_it_is_reused():
    """The vehicle's matrices and its 3D form are computed once per vehicle object and reused
    (the kernel writes into its state arrays): a second crossing with the same object, and
    one with an equal but new object, give the first crossing's numbers bit for bit."""
    bridge = continuous_bridge((15.0,), (Section(0.0, 15.0, 2e10, 12_000.0),), 0.02, n_modes=3)
    car = shinkansen_s300(1)
    run = lambda vehicle: crossing(bridge, vehicle, 200 / 3.6, [7.5], None, 20.0, track=ballastless_d51(), duration=0.4)  # noqa: E731
    first, again, fresh = run(car), run(car), run(dataclasses.replace(car))
    assert np.abs(first.deck_acceleration).max() > 0.0
    for other in (again, fresh):
        assert np.array_equal(other.wheel_forces, first.wheel_forces)
        assert np.array_equal(other.deck_acceleration, first.deck_acceleration)
