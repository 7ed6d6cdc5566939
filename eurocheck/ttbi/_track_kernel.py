"""Compiled beams of the layered track (`track`, `track3d`): the rails' and the slab's bending
on their nodes by cubic Hermite elements, the forces a rail's nodal deflections and rotations
give, and the Hermite weights with which a wheel's contact force goes to the rail's nodes as
work-equivalent nodal forces and moments (the kernel that integrates the track: `_track_kernel3d`).
"""

from __future__ import annotations

import numpy as np

from eurocheck import kernel_cache
from eurocheck.callee import callable_callee, callee


@callee
def hermite(xi, h):
    """Cubic Hermite shape functions at xi in [0, 1] of an element of length h: weights of
    (w_i, theta_i, w_i+1, theta_i+1)."""
    x2 = xi * xi
    x3 = x2 * xi
    return 1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)


@callee
def _scaled_rhs(z, moments, h, EI, reciprocal, work):
    """work_j = r_j rhs_j, the right-hand side of A theta = (h/EI) M - (6/h) d (see `beam_forces`)
    scaled as the forward elimination takes it: no recurrence, so the loop vectorises."""
    n = z.size
    scale = 6.0 / h
    lever = h / EI
    for j in range(1, n - 1):
        work[j] = (moments[j] * lever - scale * (z[j - 1] - z[j + 1])) * reciprocal[j]
    # the free ends: d_0 = w_0 - w_1, d_n-1 = w_n-2 - w_n-1
    work[0] = (moments[0] * lever - scale * (z[0] - z[1])) * reciprocal[0]
    work[n - 1] = (moments[n - 1] * lever - scale * (z[n - 2] - z[n - 1])) * reciprocal[n - 1]


@callee
def _nodal_bending(z, theta, h, EI, force):
    """force_j -= (EI/h^3)(K_ww w + K_wt theta)_j of the Hermite chain with rotations theta."""
    n = z.size
    c = EI / h**3
    six_h = 6.0 * h
    # interior nodes: both neighbouring elements, 12 (2 w_j - w_j-1 - w_j+1) + 6 h (theta_j+1 - theta_j-1)
    for j in range(1, n - 1):
        total = 12.0 * (2.0 * z[j] - z[j - 1] - z[j + 1]) + six_h * (theta[j + 1] - theta[j - 1])
        force[j] -= c * total
    force[0] -= c * (12.0 * (z[0] - z[1]) + six_h * (theta[0] + theta[1]))
    last = n - 1
    force[last] -= c * (12.0 * (z[last] - z[last - 1]) - six_h * (theta[last - 1] + theta[last]))


@callable_callee
def beam_forces(z, h, EI, reciprocal, upper, moments, theta, work, force):
    """Bending forces of a chain of cubic Hermite beam elements between the nodes (deflections z),
    its rotations condensed statically (massless): A theta = (h/EI) M - (6/h) d with A =
    tridiag(2, 8, 2) (4 at the free ends), d_j = w_{j-1} - w_{j+1}, M the applied nodal moments,
    solved by the Thomas algorithm (`reciprocal`, `upper` from `thomas_factors`); then
    f_j = -(EI/h^3)(K_ww w + K_wt theta)_j is added to force[j]."""
    # forward elimination: work_j = r_j rhs_j - u_j work_j-1 (u_j = 2 r_j), the recurrence alone
    # in its loop
    _scaled_rhs(z, moments, h, EI, reciprocal, work)
    previous = 0.0
    for j in range(z.size):
        previous = work[j] - upper[j] * previous
        work[j] = previous
    following = 0.0
    for j in range(z.size - 1, -1, -1):
        following = work[j] - upper[j] * following
        theta[j] = following
    _nodal_bending(z, theta, h, EI, force)


@callable_callee
def two_beam_forces(
    z_a, z_b, h, EI_a, EI_b, reciprocal, upper, moments_a, moments_b, theta_a, theta_b, work_a, work_b, force_a, force_b
):
    """`beam_forces` of two beams on the same supports (rail and slab), the same arithmetic with
    the two eliminations in one loop: each recurrence is a chain of dependent operations, and two
    independent chains run in the time of one."""
    _scaled_rhs(z_a, moments_a, h, EI_a, reciprocal, work_a)
    _scaled_rhs(z_b, moments_b, h, EI_b, reciprocal, work_b)
    previous_a = previous_b = 0.0
    for j in range(z_a.size):
        previous_a = work_a[j] - upper[j] * previous_a
        previous_b = work_b[j] - upper[j] * previous_b
        work_a[j] = previous_a
        work_b[j] = previous_b
    following_a = following_b = 0.0
    for j in range(z_a.size - 1, -1, -1):
        following_a = work_a[j] - upper[j] * following_a
        following_b = work_b[j] - upper[j] * following_b
        theta_a[j] = following_a
        theta_b[j] = following_b
    _nodal_bending(z_a, theta_a, h, EI_a, force_a)
    _nodal_bending(z_b, theta_b, h, EI_b, force_b)


def thomas_factors(n):
    """Forward-elimination factors of tridiag(2, 8, 2) with 4 at both ends (see `beam_forces`):
    the reciprocals of the eliminated diagonal and the upper factors (once per run, in Python:
    no kernel to compile)."""
    denominator = np.zeros(n)
    upper = np.zeros(n)
    for j in range(n):
        diagonal = 4.0 if (j == 0 or j == n - 1) else 8.0
        denominator[j] = diagonal - (2.0 * upper[j - 1] if j > 0 else 0.0)
        upper[j] = 2.0 / denominator[j]
    return 1.0 / denominator, upper


kernel_cache.refresh(beam_forces)  # before any cached kernel of this module loads
