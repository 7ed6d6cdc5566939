"""Compiled 3D crossing: vehicles on two rails with lateral, roll and yaw freedoms, wheel-rail
contact with creep, coupled to a modal bridge (see `eurocheck.ttbi.crossing3d`).

Frame and signs (SAE vehicle frame, right-handed): x forward (direction of travel), y to the
RIGHT, z DOWN (down positive, as every vertical displacement in eurocheck). Roll phi about x
(right side down positive), pitch theta about y (a point s ahead of the centre moves z - s theta),
yaw psi about z (nose to the right positive). A point (a ahead, s to the right, h below the
centre) of a body moves  u_x = -s psi + h theta,  u_y = y + a psi - h phi,  u_z = z + s phi - a theta.
Wheels: two per wheelset, LEFT (s = -b0) then RIGHT (s = +b0); wheel i of wheelset j is 2 j + i.

Contact, per wheel side and contact point k (1 tread, 2 flange), tabulated against the wheel's
lateral offset from its rail y_rel = y_w - y_rail on a uniform grid (linear between the nodes and
linearly extrapolated beyond them; a NaN approach = the point is absent there):
  d_k = z_w + s phi_w - z_rail + e_k(y_rel)        vertical approach [m]
  N_k = C_H,k (d_k cos gamma_k)^1.5, zero when d_k cos gamma_k <= 0 (one-sided Hertz)
  creepages (velocities of the wheel's material point relative to the rail, over V):
    xi_x  = 1 - r_k / r0 - s psi' / V - s / R
    xi_y  = (y_w' - V psi_w - r_k phi_w' - y_rail') / (V cos gamma_k)
    xi_sp = sin(gamma_k) / r0 - psi' cos(gamma_k) / V - cos(gamma_k) / R
  1 / R (`curvature`, positive for a curve to the right, 0 on straight track): in a curve every
  DOF is measured in the wheelset's track-following frame, which turns at V / R; the wheelset's
  yaw rate is psi' + V / R, so the wheel at s runs at V (1 - s / R) (the outer wheel, s = -b0 in
  a right curve, gets + b0 / R) and the spin gains - cos(gamma) / R: the kinematic curve terms of
  Iwnicki (ed., 2006), Handbook of Railway Vehicle Dynamics, ch. 4 (after Wickens) and Knothe &
  Stichel (2017), Rail Vehicle Dynamics, ch. 7 (steady curving) [verify chapter numbers]. The
  lateral creepage has no curve term: psi is the yaw from the local tangent. The frame's
  pseudo-forces (centrifugal force, gravity on the canted track) are constant: they enter with
  gravity (states3d.curve_loads).
  y_rail' is the rail's material velocity, the deck's lateral vibration sum phi_lat q' alone: the
  convective V dy_rail/dx of an irregularity or of the deflected deck is not a slip (a rail laid at
  a small angle alpha is rolled along with psi = alpha, y' = V alpha and xi_y = 0: all in the
  ground frame, straight track).
  In xi_y, - V psi: the wheel rolls along its heading psi, so its contact point moves sideways at
  y' - V psi (Knothe & Stichel's y'/V - psi). With + V psi (as first specified for this kernel) a
  coned wheelset steered away from the centre and drifted off exponentially instead of oscillating.
  xi_sp is the wheel's angular velocity (0, -V/r0, psi') on the contact normal n = (0, -sin gamma,
  -cos gamma) (from the rail into the wheel) over V: positive on the right wheel of a centred coned
  wheelset, as in Garg & Dukkipati (1984), Dynamics of Railway Vehicle Systems, ch. 5 and Iwnicki
  (ed., 2006), Handbook of Railway Vehicle Dynamics, ch. 4 (linear Kalker theory).
  Kalker's coefficients with the Hertz ellipse a, b ~ N^(1/3) (so ab ~ N^(2/3)):
    f11 = k11 N^(2/3), f22 = k22 N^(2/3), f23 = k23 N, f33 = k33 N^(4/3)
    F_x = -f11 xi_x,  F_t = -f22 xi_y - f23 xi_sp,  M_sp = f23 xi_y - f33 xi_sp
  F_x and F_t saturated together by Shen, Hedrick & Elkins (1983): eps = |(F_x, F_t)| / (mu N),
  factor (eps - eps^2/3 + eps^3/27) / eps for eps <= 3, 1 / eps above; M_sp is not saturated.
Force on the wheelset from point k (lateral creep F_t along the tangent (cos gamma, -sin gamma)
in (y, z); contact point at (0, s, r_k) from the wheelset centre: its lateral drift across the
tread and the flange point's lead ahead of the axle are neglected):
  F_y = -N sin gamma + F_t cos gamma,  F_z = -N cos gamma - F_t sin gamma,
  M_roll = s F_z - r_k F_y,  M_yaw = -s F_x - M_sp cos gamma.
The rail receives the opposite: Q = -F_z (down positive) and Y = -F_y (right positive) per wheel,
into the bridge's modal loads as Q phi_vertical(rail) + Y phi_lateral(rail).

Integration (`_kernel`): Zhai's explicit scheme for the vehicle DOFs, the exact modal propagator
for the bridge under the wheel forces at the step's midpoint (1.5 F - 0.5 F-) ramped between the
wheels' positions at the start and the end of the step.

Rigid contact (`rigid`, for validation against moving masses; wheelsets without lateral, roll and
yaw DOFs): each wheelset follows the mean height of its two rails, z = r + psi q with psi the mean
of the two rails' vertical shapes and r the mean irregularity, so z' = V r' + psi q' + V psi' q and
z'' = psi q'' + h, h = V^2 r'' + 2 V psi' q' + V^2 psi'' q. Its inertia enters the modal equations:
(I + sum m_w psi psi^T) q'' = -2 zeta omega q' - omega^2 q + sum (F_w - m_w h) psi over the wheelsets
on the deck, F_w the suspension's force and the weight on the wheelset (`_kernel._solve_added_mass`);
its contact force F_w - m_w z'', half on each wheel. The bridge then advances under these forces as
under the Hertz contact's.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eurocheck import kernel_cache
from eurocheck.callee import callee, inlined_callee
from eurocheck.ttbi._kernel import _dot, _shape, _solve_added_mass, modal_step, zhai_step

LEFT, RIGHT = 0, 1
#: rows of the irregularity arrays: vertical left, vertical right, lateral left, lateral right
Z_LEFT, Z_RIGHT, Y_LEFT, Y_RIGHT = 0, 1, 2, 3


@callee
def _csr_force(indptr, indices, data, x, out):
    """out -= A x for A in CSR form (the suspension's K u or C u')."""
    for i in range(indptr.size - 1):
        total = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            total += data[p] * x[indices[p]]
        out[i] -= total


@callee
def _locate(y0, dy, n, y):
    """Node i and fraction t of y on the uniform grid y0 + dy i (n nodes); t outside [0, 1] beyond
    the ends, so that `_lerp` extrapolates linearly (a flange keeps rising)."""
    f = (y - y0) / dy
    i = min(max(int(math.floor(f)), 0), n - 2)
    return i, f - i


@callee
def _lerp(values, i, t):
    return values[i] + t * (values[i + 1] - values[i])


@callee
def _rails_at(irr, x0, dx, x, out):
    """The four irregularities at x, linear between samples, zero off the grid."""
    f = (x - x0) / dx
    i = int(math.floor(f))
    inside = 0 <= i < irr.shape[1] - 1
    for row in range(4):
        out[row] = _lerp(irr[row], i, f - i) if inside else 0.0


@callee
def _saturation(t_lin, mu_n):
    """Shen-Hedrick-Elkins (1983) factor on the linear creep force's magnitude t_lin [N]."""
    if mu_n <= 0.0:
        return 0.0  # no friction: no tangential force
    if t_lin <= 0.0:
        return 1.0
    eps = t_lin / mu_n
    if eps <= 3.0:
        return 1.0 - eps / 3.0 + eps * eps / 27.0
    return 1.0 / eps


@callee
def _value(u, dof):
    return u[dof] if dof >= 0 else 0.0


@callee
def _shapes_at(x, on, components, xb, coefficients, piece, phi, scratch):
    """The first `components` of the four rail shapes (vertical left, right; lateral left,
    right) at x; the piece index moves forward only (the wheels do)."""
    while piece < xb.size - 2 and x > xb[piece + 1]:
        piece += 1
    if on:
        for c in range(components):
            _shape(xb, coefficients[c], x, piece, phi[c], scratch, scratch, False)
    return piece


@callee
def _modal_load(Q, Y, on, phi, lateral, mirrored, out):
    """sum over the wheels on the deck of Q phi_vertical(rail) + Y phi_lateral(rail); `mirrored`:
    the right rail's vertical shape is the left's (`_positions` left it out)."""
    for m in range(out.size):
        out[m] = 0.0
    for j in range(on.size):
        if on[j]:
            for i in range(2):
                q_w, y_w = Q[2 * j + i], Y[2 * j + i]
                shape = phi[j, LEFT if mirrored else i]
                for m in range(out.size):
                    out[m] += q_w * shape[m]
                if lateral:
                    for m in range(out.size):
                        out[m] += y_w * phi[j, 2 + i, m]


@inlined_callee
def _creep(i, k, s, r0, speed, n, n23, cg, sg, r_k, ydw, phid_w, psi_w, psid_w, yd_rail, k11, k22, k23, k33, mu, curvature):
    """Saturated creep forces (F_x, F_t) and spin moment M_sp of point k of wheel side i (module docstring)."""
    # the curve terms are separate subtractions: with curvature 0 they subtract an exact zero,
    # so that straight track gives the same bits as before the curve was added
    xi_x = 1.0 - r_k / r0 - s * psid_w / speed - s * curvature
    xi_y = (ydw - speed * psi_w - r_k * phid_w - yd_rail) / (speed * cg)
    xi_sp = sg / r0 - psid_w * cg / speed - cg * curvature
    f_x = -k11[i, k] * n23 * xi_x
    f_t = -k22[i, k] * n23 * xi_y - k23[i, k] * n * xi_sp
    m_sp = k23[i, k] * n * xi_y - k33[i, k] * n23 * n23 * xi_sp
    factor = _saturation(math.sqrt(f_x * f_x + f_t * f_t), mu * n)
    return f_x * factor, f_t * factor, m_sp


@inlined_callee
def _wheel_contact(i, s, r0, speed, zw, yw, phi_w, ydw, phid_w, psi_w, psid_w, z_rail, y_rail, yd_rail,
                   e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, out):  # fmt: skip
    """Forces of every contact point of wheel side i on its wheelset: out = (F_y, F_z, M_roll,
    M_yaw, flange point in contact, any point in contact). c_h23 = c_h^(2/3): N^(2/3) = c_h23 delta."""
    node, t = _locate(y0, dy, e.shape[2], yw - y_rail)
    fy = fz = m_roll = m_yaw = 0.0
    flange = touching = 0.0
    for k in range(e.shape[1]):
        e_k = _lerp(e[i, k], node, t)
        if math.isnan(e_k):
            continue
        g = _lerp(gamma[i, k], node, t)
        cg, sg = (1.0, 0.0) if g == 0.0 else (math.cos(g), math.sin(g))  # a flat tread: no trigonometry
        delta = (zw + s * phi_w - z_rail + e_k) * cg
        if delta <= 0.0:
            continue
        r_k = _lerp(radius[i, k], node, t)
        n = c_h[i, k] * delta * math.sqrt(delta)
        f_x = f_t = m_sp = 0.0
        if k11[i, k] != 0.0 or k22[i, k] != 0.0 or k23[i, k] != 0.0 or k33[i, k] != 0.0:
            f_x, f_t, m_sp = _creep(i, k, s, r0, speed, n, c_h23[i, k] * delta, cg, sg, r_k, ydw, phid_w, psi_w, psid_w, yd_rail, k11, k22, k23, k33, mu, curvature)
        f_y = -n * sg + f_t * cg
        f_z = -n * cg - f_t * sg
        fy += f_y
        fz += f_z
        m_roll += s * f_z - r_k * f_y
        m_yaw += -s * f_x - m_sp * cg
        touching = 1.0
        if k == 1:
            flange = 1.0
    out[0], out[1], out[2], out[3], out[4], out[5] = fy, fz, m_roll, m_yaw, flange, touching


@numba.njit(cache=True)
def contact_forces_at_rest(q, rails, speed, b0, r0, e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, out):
    """out[j, i] = (F_y, F_z, M_roll, M_yaw) of wheel side i (LEFT, RIGHT) on wheelset j at rest
    (every velocity zero; the creep forces as at `speed` [m/s]), q[j] its (y, z, roll, yaw) [m,
    rad], on the rails rails[j] (z left, z right, y left, y right [m]): the static and steady
    states (states3d, track3d_start) evaluate every wheelset in one call from Python."""
    work = np.zeros(6)
    for j in range(q.shape[0]):
        for i in range(2):
            s = -b0[j] if i == LEFT else b0[j]
            _wheel_contact(i, s, r0[j], speed, q[j, 1], q[j, 0], q[j, 2], 0.0, 0.0, q[j, 3], 0.0, rails[j, Z_LEFT + i], rails[j, Y_LEFT + i], 0.0,
                           e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, work)  # fmt: skip
            for a in range(4):
                out[j, i, a] = work[a]


@callee
def _take_wheel_forces(work, w, dof_z, dof_y, dof_roll, dof_yaw, Y, Q, flange, touching, force_v):
    """Wheel w's contact (`work` of _wheel_contact): its Y, Q, flange and touching flags, and its
    forces on its wheelset's DOFs (a DOF index below 0: that freedom is absent)."""
    Y[w], Q[w], flange[w], touching[w] = -work[0], -work[1], work[4], work[5]
    force_v[dof_z] += work[1]
    if dof_y >= 0:
        force_v[dof_y] += work[0]
    if dof_roll >= 0:
        force_v[dof_roll] += work[2]
    if dof_yaw >= 0:
        force_v[dof_yaw] += work[3]


@callee
def _contact_forces(front, speed, lateral, mirrored, q, qd, u, ud, force_v, ws_offset, ws_dof, b0, r0,
                    on, phi, irr, irr_x0, irr_dx,
                    e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature,
                    Q, Y, offset, flange, touching, work, rail):  # fmt: skip
    """Every wheel's contact forces: onto the vehicle DOFs (force_v), Q and Y per wheel, each
    wheelset's offset from the track centre, flags of flange contact and of any contact.
    `mirrored`: each right wheel meets exactly what its left wheel meets (`crossing3d.sides_mirror`)
    and takes the left wheel's contact, roll and yaw moments included, whose sign would differ:
    only for wheelsets without roll and yaw DOFs."""
    for j in range(ws_offset.size):
        x = front - ws_offset[j]
        dof_y, dof_z, dof_roll, dof_yaw = ws_dof[j, 0], ws_dof[j, 1], ws_dof[j, 2], ws_dof[j, 3]
        zw, yw, phi_w, psi_w = u[dof_z], _value(u, dof_y), _value(u, dof_roll), _value(u, dof_yaw)
        ydw, phid_w, psid_w = _value(ud, dof_y), _value(ud, dof_roll), _value(ud, dof_yaw)
        centre = 0.0
        _rails_at(irr, irr_x0, irr_dx, x, rail)
        for i in range(2):
            if mirrored and i == RIGHT:  # `work` holds the left wheel's contact, both rails are equal
                centre += 0.5 * rail[Y_LEFT]
                _take_wheel_forces(work, 2 * j + i, dof_z, dof_y, dof_roll, dof_yaw, Y, Q, flange, touching, force_v)
                continue
            s = b0[j] if i == RIGHT else -b0[j]
            z_rail, y_rail, yd_rail = rail[Z_LEFT + i], rail[Y_LEFT + i], 0.0
            if on[j]:
                z_rail += _dot(phi[j, i], q)
                if lateral:
                    y_rail += _dot(phi[j, 2 + i], q)
                    yd_rail = _dot(phi[j, 2 + i], qd)  # the rail's material velocity (module docstring)
            centre += 0.5 * y_rail
            _wheel_contact(i, s, r0[j], speed, zw, yw, phi_w, ydw, phid_w, psi_w, psid_w, z_rail, y_rail, yd_rail,
                           e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, work)  # fmt: skip
            _take_wheel_forces(work, 2 * j + i, dof_z, dof_y, dof_roll, dof_yaw, Y, Q, flange, touching, force_v)
        offset[j] = yw - centre


@callee
def _positions(front, ws_offset, deck_length, lateral, mirrored, xb, coefficients, piece, on, phi, scratch):
    """Which wheelsets stand on the deck at this front position, and the rail shapes under them
    (`mirrored`: the left rail's vertical shape alone, the right's the same)."""
    components = 1 if mirrored else (4 if lateral else 2)
    for j in range(ws_offset.size):
        x = front - ws_offset[j]
        on[j] = 0.0 <= x <= deck_length
        piece[j] = _shapes_at(x, on[j], components, xb, coefficients, piece[j], phi[j], scratch)


@callee
def _channels(udd, dofs, coefficients, out, k):
    """Carbody accelerations: channel c is sum_t coefficients[c, t] udd[dofs[c, t]] (dofs -1 = unused)."""
    for c in range(dofs.shape[0]):
        total = 0.0
        for t in range(dofs.shape[1]):
            if dofs[c, t] >= 0:
                total += coefficients[c, t] * udd[dofs[c, t]]
        out[c, k] = total


@callee
def _deck_points(point_phi, q, qdd, d_out, a_out, k):
    """Deck displacement and acceleration at the points (modal superposition), sample k."""
    for p in range(point_phi.shape[0]):
        d_out[p, k] = _dot(point_phi[p], q)
        a_out[p, k] = _dot(point_phi[p], qdd)


@callee
def _rigid_rails(front, speed, q, qd, u, ud, ws_offset, ws_dof, on, xb, coefficients, piece, irr, irr_d1, irr_d2, irr_x0, irr_dx,
                 psi, psi1, psi2, h, shape, shape1, shape2, rail, slope, curvature):  # fmt: skip
    """Rigid contact (module docstring): each wheelset's z and z' from its rails, psi (n_ws,
    n_modes) the mean vertical shape under it, h[j] its acceleration less psi q''."""
    for j in range(ws_offset.size):
        x = front - ws_offset[j]
        _rails_at(irr, irr_x0, irr_dx, x, rail)
        _rails_at(irr_d1, irr_x0, irr_dx, x, slope)
        _rails_at(irr_d2, irr_x0, irr_dx, x, curvature)
        z = 0.5 * (rail[Z_LEFT] + rail[Z_RIGHT])
        zd = speed * 0.5 * (slope[Z_LEFT] + slope[Z_RIGHT])
        acc = speed * speed * 0.5 * (curvature[Z_LEFT] + curvature[Z_RIGHT])
        if on[j]:
            _shape(xb, coefficients[0], x, piece[j], psi[j], psi1[j], psi2[j], True)
            _shape(xb, coefficients[1], x, piece[j], shape, shape1, shape2, True)
            for m in range(q.size):
                psi[j, m] = 0.5 * (psi[j, m] + shape[m])
                psi1[j, m] = 0.5 * (psi1[j, m] + shape1[m])
                psi2[j, m] = 0.5 * (psi2[j, m] + shape2[m])
            z += _dot(psi[j], q)
            zd += _dot(psi[j], qd) + speed * _dot(psi1[j], q)
            acc += 2.0 * speed * _dot(psi1[j], qd) + speed * speed * _dot(psi2[j], q)
        u[ws_dof[j, 1]] = z
        ud[ws_dof[j, 1]] = zd
        h[j] = acc


@callee
def _rigid_contact(omega, zeta, q, qd, mass, force_v, ws_dof, on, psi, h, wheelset_mass, rhs, rows, gram, y, qdd, udd, Q, Y):
    """Rigid contact: q'' with the wheelsets' inertia (module docstring), every DOF's acceleration
    and each wheel's force (half its wheelset's)."""
    for m in range(q.size):
        rhs[m] = -2.0 * zeta[m] * omega[m] * qd[m] - omega[m] * omega[m] * q[m]
    for j in range(ws_dof.shape[0]):
        if on[j]:
            load = force_v[ws_dof[j, 1]] - wheelset_mass[j] * h[j]
            for m in range(q.size):
                rhs[m] += load * psi[j, m]
    _solve_added_mass(rhs, on, wheelset_mass, psi, rows, gram, y, qdd)
    for i in range(mass.size):
        udd[i] = force_v[i] / mass[i] if mass[i] > 0.0 else 0.0
    for j in range(ws_dof.shape[0]):
        acc = h[j] + (_dot(psi[j], qdd) if on[j] else 0.0)
        udd[ws_dof[j, 1]] = acc
        Q[2 * j] = Q[2 * j + 1] = 0.5 * (force_v[ws_dof[j, 1]] - wheelset_mass[j] * acc)
        Y[2 * j] = Y[2 * j + 1] = 0.0


@numba.njit(cache=True)
def integrate3d(
    omega, zeta, propagator, xb, coefficients, deck_length, lateral, mirrored,
    mass, k_indptr, k_indices, k_data, c_indptr, c_indices, c_data, gravity,
    ws_offset, ws_dof, b0, r0,
    e, gamma, radius, y0, dy, c_h, k11, k22, k23, k33, mu, curvature,
    irr, irr_x0, irr_dx, rigid, irr_d1, irr_d2,
    speed, x_front0, dt, n_steps, out_every,
    point_v, point_l, channel_dof, channel_coef,
    q, qd, u, ud,
):  # fmt: skip
    """Integrate from the given state (modified in place). coefficients (4, n_pieces, 4, n_modes):
    vertical shape at the left rail, at the right rail, lateral shape at the left rail, at the
    right rail (y right positive); `lateral` False skips the lateral shapes; `mirrored`: each
    right wheel meets what its left wheel meets (`_contact_forces`), so that only the left rail's
    vertical shape is evaluated and the right wheel takes the left wheel's contact and rails: only
    as `crossing3d.sides_mirror` allows it (`lateral` False, both rails' shapes and
    irregularities equal, no roll or yaw DOF, flat treads, straight track). ws_dof (n_ws, 4): DOF
    of each wheelset's y, z, roll, yaw (-1 absent; z required). Contact tables e, gamma, radius
    (2 sides, n_points, n_grid) on the grid y0 + dy i; c_h, k11.. (2, n_points). irr (4, n):
    irregularities (Z_LEFT, Z_RIGHT, Y_LEFT, Y_RIGHT) on x0 + dx i. curvature: 1 / R [1/m] of a
    constant curve (positive to the right; 0.0 straight), its loads already in `gravity`.
    `rigid`: rigid contact (module docstring), irr_d1, irr_d2 the irregularities' first and
    second x-derivatives (as irr; read only with `rigid`).
    Returns (time, Q, Y, offset, deck vertical displacement, acceleration, deck lateral displacement,
    acceleration, carbody channels, flange-contact counts, lift-off counts), every out_every steps."""
    n_m, n_v, n_ws = omega.size, mass.size, ws_offset.size
    n_wh = 2 * n_ws
    n_out = n_steps // out_every + 1
    t_out = np.zeros(n_out)
    q_out, y_out = np.zeros((n_wh, n_out)), np.zeros((n_wh, n_out))
    off_out = np.zeros((n_ws, n_out))
    dv_out, av_out = np.zeros((point_v.shape[0], n_out)), np.zeros((point_v.shape[0], n_out))
    dl_out, al_out = np.zeros((point_l.shape[0], n_out)), np.zeros((point_l.shape[0], n_out))
    ch_out = np.zeros((channel_dof.shape[0], n_out))
    flange_count, lift_count = np.zeros(n_wh, dtype=np.int64), np.zeros(n_wh, dtype=np.int64)
    piece = np.zeros(n_ws, dtype=np.int64)
    on, next_on = np.zeros(n_ws, dtype=np.bool_), np.zeros(n_ws, dtype=np.bool_)
    phi, next_phi = np.zeros((n_ws, 4, n_m)), np.zeros((n_ws, 4, n_m))
    qdd, udd, udd_prev, force_v = np.zeros(n_m), np.zeros(n_v), np.zeros(n_v), np.zeros(n_v)
    Q, Y, Q_prev, Y_prev = np.zeros(n_wh), np.zeros(n_wh), np.zeros(n_wh), np.zeros(n_wh)
    Q_mid, Y_mid = np.zeros(n_wh), np.zeros(n_wh)
    offset, flange, touching, work = np.zeros(n_ws), np.zeros(n_wh), np.zeros(n_wh), np.zeros(6)
    load_start, load_end, scratch = np.zeros(n_m), np.zeros(n_m), np.zeros(n_m)
    rail = np.zeros(4)
    c_h23 = c_h ** (2.0 / 3.0)
    # rigid contact only: mean shapes under the wheelsets, their accelerations, the added-mass solve
    n_rigid = n_ws if rigid else 0
    psi, psi1, psi2 = np.zeros((n_rigid, n_m)), np.zeros((n_rigid, n_m)), np.zeros((n_rigid, n_m))
    shape, shape1, shape2, rhs = np.zeros(n_m), np.zeros(n_m), np.zeros(n_m), np.zeros(n_m)
    h, rows, gram, y_solve = np.zeros(n_rigid), np.zeros((n_rigid, n_m)), np.zeros((n_rigid, n_rigid)), np.zeros(n_rigid)
    slope, curvature_irr = np.zeros(4), np.zeros(4)
    wheelset_mass = np.zeros(n_rigid)
    for j in range(n_rigid):
        wheelset_mass[j] = mass[ws_dof[j, 1]]
    k_out = 0
    _positions(x_front0, ws_offset, deck_length, lateral, mirrored, xb, coefficients, piece, on, phi, scratch)
    for step in range(n_steps + 1):
        t = step * dt
        front = x_front0 + speed * t
        if rigid:
            _rigid_rails(front, speed, q, qd, u, ud, ws_offset, ws_dof, on, xb, coefficients, piece, irr, irr_d1, irr_d2, irr_x0, irr_dx,
                         psi, psi1, psi2, h, shape, shape1, shape2, rail, slope, curvature_irr)  # fmt: skip
        for i in range(n_v):
            force_v[i] = gravity[i]
        _csr_force(k_indptr, k_indices, k_data, u, force_v)
        _csr_force(c_indptr, c_indices, c_data, ud, force_v)
        if rigid:
            _rigid_contact(omega, zeta, q, qd, mass, force_v, ws_dof, on, psi, h, wheelset_mass, rhs, rows, gram, y_solve, qdd, udd, Q, Y)
        else:
            _contact_forces(front, speed, lateral, mirrored, q, qd, u, ud, force_v, ws_offset, ws_dof, b0, r0,
                            on, phi, irr, irr_x0, irr_dx,
                            e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature,
                            Q, Y, offset, flange, touching, work, rail)  # fmt: skip
            for w in range(n_wh):
                if flange[w] > 0.0:
                    flange_count[w] += 1
                if touching[w] == 0.0:
                    lift_count[w] += 1
            for i in range(n_v):
                udd[i] = force_v[i] / mass[i]
        if step % out_every == 0 and k_out < n_out:
            if not rigid:  # (rigid contact solved for q'')
                _modal_load(Q, Y, on, phi, lateral, mirrored, load_start)
                for m in range(n_m):  # the modal accelerations are output only
                    qdd[m] = load_start[m] - 2.0 * zeta[m] * omega[m] * qd[m] - omega[m] * omega[m] * q[m]
            t_out[k_out] = t
            q_out[:, k_out], y_out[:, k_out], off_out[:, k_out] = Q, Y, offset
            _deck_points(point_v, q, qdd, dv_out, av_out, k_out)
            _deck_points(point_l, q, qdd, dl_out, al_out, k_out)
            _channels(udd, channel_dof, channel_coef, ch_out, k_out)
            k_out += 1
        if step == n_steps:
            break
        for w in range(n_wh):
            Q_mid[w] = Q[w] if step == 0 else 1.5 * Q[w] - 0.5 * Q_prev[w]
            Y_mid[w] = Y[w] if step == 0 else 1.5 * Y[w] - 0.5 * Y_prev[w]
            Q_prev[w], Y_prev[w] = Q[w], Y[w]
        _positions(front + speed * dt, ws_offset, deck_length, lateral, mirrored, xb, coefficients, piece, next_on, next_phi, scratch)
        _modal_load(Q_mid, Y_mid, on, phi, lateral, mirrored, load_start)
        _modal_load(Q_mid, Y_mid, next_on, next_phi, lateral, mirrored, load_end)
        modal_step(q, qd, load_start, load_end, propagator)
        zhai_step(u, ud, udd, udd_prev, dt, step == 0)
        phi, next_phi = next_phi, phi
        on, next_on = next_on, on
    return (t_out[:k_out], q_out[:, :k_out], y_out[:, :k_out], off_out[:, :k_out], dv_out[:, :k_out], av_out[:, :k_out],
            dl_out[:, :k_out], al_out[:, :k_out], ch_out[:, :k_out], flange_count, lift_count)  # fmt: skip


kernel_cache.refresh(integrate3d)  # before any cached kernel of this module loads
