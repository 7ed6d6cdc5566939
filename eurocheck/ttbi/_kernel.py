"""The time integration of the coupled vehicle-bridge system, the parts every kernel shares
(`_kernel3d`, the crossing on rigid rails; `_track_kernel`, `_track_kernel3d`, on a track).

Vehicles: Zhai's explicit two-step scheme (Zhai 1996, Int. J. Numer. Meth. Engng 39, 4199-4214):
    X+ = X + V dt + (1/2 + psi) A dt^2 - psi A- dt^2,   V+ = V + (1 + phi) A dt - phi A- dt,
psi = phi = 1/2, the first step with psi = phi = 0. Every force is evaluated from the state, so the
one-sided Hertz contact needs no iteration.

Bridge: each modal coordinate q'' + 2 zeta omega q' + omega^2 q = f(t) advances by the exact
solution for a force linear over the step (`modal_propagator`, `modal_step`). The wheel forces
are taken at the step's midpoint by the Adams-Bashforth extrapolation 1.5 F - 0.5 F- (second
order, like Zhai's scheme) and held over the step; their modal loads go linearly from the wheels'
positions at the start to those at the end. (Extrapolating to the step's end, 2 F - F-, diverged
on the ballasted track.) No mode limits the step: the vehicles, contact and track set it.
"""

from __future__ import annotations

import math

import numpy as np

from eurocheck import kernel_cache
from eurocheck.callee import callable_callee, callee

PSI = 0.5
PHI = 0.5
#: Modal coordinates below this are set to zero [m kg^0.5, m kg^0.5/s]: far below any response
#: (1e-200), far above the subnormal numbers (1e-308) whose arithmetic is slow.
NEGLIGIBLE = 1e-200


@callee
def _shape(xb, coefficients, x, piece, out, out_d1, out_d2, derivatives):
    """Shapes (and with `derivatives` their first two x-derivatives) at x on piece `piece` (found
    by the caller); coefficients (n_pieces, 4, n_modes): each power's modes contiguous (SIMD)."""
    xi = x - xb[piece]
    c0, c1, c2, c3 = coefficients[piece, 0], coefficients[piece, 1], coefficients[piece, 2], coefficients[piece, 3]
    for m in range(c0.size):
        out[m] = c0[m] + xi * (c1[m] + xi * (c2[m] + xi * c3[m]))
    if derivatives:
        for m in range(c0.size):
            out_d1[m] = c1[m] + xi * (2.0 * c2[m] + 3.0 * xi * c3[m])
            out_d2[m] = 2.0 * c2[m] + 6.0 * xi * c3[m]


@callee
def _dot(a, b):
    """sum a[i] b[i] with four partial sums (a shorter dependency chain than one running sum)."""
    s0 = s1 = s2 = s3 = 0.0
    n = a.size
    i = 0
    while i + 4 <= n:
        s0 += a[i] * b[i]
        s1 += a[i + 1] * b[i + 1]
        s2 += a[i + 2] * b[i + 2]
        s3 += a[i + 3] * b[i + 3]
        i += 4
    while i < n:
        s0 += a[i] * b[i]
        i += 1
    return (s0 + s1) + (s2 + s3)


@callee
def zhai_step(x, v, a, a_prev, dt, first):
    """One step of Zhai's scheme for every DOF of (x, v) with accelerations a (now) and a_prev."""
    psi = 0.0 if first else PSI
    phi = 0.0 if first else PHI
    for i in range(x.size):
        x[i] += v[i] * dt + ((0.5 + psi) * a[i] - psi * a_prev[i]) * dt * dt
        v[i] += ((1.0 + phi) * a[i] - phi * a_prev[i]) * dt
        a_prev[i] = a[i]


def _expm4(A):
    """exp(A) of a stack of 4 x 4 matrices (n, 4, 4): Taylor series to order 18 of A / 2^s (norm
    at most 1/2), then s squarings (at most about 4e-16 relative truncation before squaring); s
    per matrix."""
    norm = np.abs(A).sum(axis=2).max(axis=1)
    s = np.where(norm > 0.5, np.ceil(np.log2(np.maximum(norm, 0.5) / 0.5)), 0.0).astype(np.int64)
    X = A / (2.0**s)[:, None, None]
    E = np.broadcast_to(np.eye(4), A.shape).copy()
    term = E.copy()
    for k in range(1, 19):
        term = (term @ X) / k
        E += term
    for squaring in range(int(s.max(initial=0))):
        E = np.where((squaring < s)[:, None, None], E @ E, E)
    return E


def modal_propagator(omega, zeta, dt):
    """Exact one-step update of q'' + 2 zeta omega q' + omega^2 q = f0 + s tau / dt, tau in [0, dt],
    for every mode: (8, n_modes) [a11, a12, a21, a22, g0, g1, h0, h1] with
    q+ = a11 q + a12 q' + g0 f0 + g1 s,   q'+ = a21 q + a22 q' + h0 f0 + h1 s.

    The exponential of the system augmented by the force and its slope, in the variables
    (q, q'/omega, f/omega^2, s/omega^2) whose matrix holds theta = omega dt and 1 only: accurate
    from theta << 1 (no cancellation) to theta >> 1 (no step limit), under- or overdamped.
    Once per run, in numpy (no kernel to compile).
    """
    w = np.maximum(np.asarray(omega, dtype=float), 1e-9)
    theta = w * dt
    A = np.zeros((w.size, 4, 4))
    A[:, 0, 1] = theta
    A[:, 1, 0] = -theta
    A[:, 1, 1] = -2.0 * np.asarray(zeta, dtype=float) * theta
    A[:, 1, 2] = theta
    A[:, 2, 3] = 1.0
    E = _expm4(A)
    return np.ascontiguousarray(
        np.stack([E[:, 0, 0], E[:, 0, 1] / w, w * E[:, 1, 0], E[:, 1, 1],
                  E[:, 0, 2] / w**2, E[:, 0, 3] / w**2, E[:, 1, 2] / w, E[:, 1, 3] / w])  # fmt: skip
    )


@callee
def midstep_load(modal, modal_prev, modal_mid, first):
    """The modal load at the step's midpoint into modal_mid: 1.5 f - 0.5 f- (module docstring), f
    itself at the first step; modal_prev takes f for the next step."""
    for m in range(modal.size):
        modal_mid[m] = modal[m] if first else 1.5 * modal[m] - 0.5 * modal_prev[m]
        modal_prev[m] = modal[m]


@callable_callee
def modal_step(q, qd, f0, f1, propagator):
    """Advance every mode over one step under the force going linearly from f0 to f1."""
    a11, a12, a21, a22, g0, g1, h0, h1 = propagator[0], propagator[1], propagator[2], propagator[3], propagator[4], propagator[5], propagator[6], propagator[7]
    for m in range(q.size):
        s = f1[m] - f0[m]
        q_new = a11[m] * q[m] + a12[m] * qd[m] + g0[m] * f0[m] + g1[m] * s
        qd_new = a21[m] * q[m] + a22[m] * qd[m] + h0[m] * f0[m] + h1[m] * s
        # a decayed free vibration goes to zero, not into subnormal numbers (100 x slower arithmetic)
        q[m] = q_new if abs(q_new) > NEGLIGIBLE else 0.0
        qd[m] = qd_new if abs(qd_new) > NEGLIGIBLE else 0.0


@callee
def _solve_added_mass(rhs, on, wheel_mass, wheel_phi, rows, gram, y, qdd):
    """qdd = (I + sum m_w phi_w phi_w^T)^-1 rhs over the wheels on the deck, by the Woodbury
    identity with B = sqrt(m_w) phi_w: qdd = rhs - B^T (I + B B^T)^-1 B rhs (Cholesky of the
    wheels' small matrix): O(wheels^2 modes), linear in the modes."""
    n_m = rhs.size
    n = 0
    for w in range(on.size):
        if on[w]:
            scale = math.sqrt(wheel_mass[w])
            for m in range(n_m):
                rows[n, m] = scale * wheel_phi[w, m]
            n += 1
    for m in range(n_m):
        qdd[m] = rhs[m]
    if n == 0:
        return
    for a in range(n):
        for b in range(a + 1):
            total = 0.0
            for m in range(n_m):
                total += rows[a, m] * rows[b, m]
            gram[a, b] = total + (1.0 if a == b else 0.0)
    # Cholesky in place (lower triangle), then forward and back substitution of B rhs
    for a in range(n):
        for b in range(a + 1):
            total = gram[a, b]
            for c in range(b):
                total -= gram[a, c] * gram[b, c]
            gram[a, b] = math.sqrt(total) if a == b else total / gram[b, b]
    for a in range(n):
        total = 0.0
        for m in range(n_m):
            total += rows[a, m] * rhs[m]
        for c in range(a):
            total -= gram[a, c] * y[c]
        y[a] = total / gram[a, a]
    for a in range(n - 1, -1, -1):
        total = y[a]
        for c in range(a + 1, n):
            total -= gram[c, a] * y[c]
        y[a] = total / gram[a, a]
    for a in range(n):
        for m in range(n_m):
            qdd[m] -= rows[a, m] * y[a]


kernel_cache.refresh(modal_step)  # before any cached kernel of this module loads
