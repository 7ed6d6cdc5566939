"""Compiled 3D crossing on the two-rail track (see `eurocheck.ttbi.track3d`): the vehicles and the
wheel-rail contact of `_kernel3d`, the rails, the slab and the sleepers as beams of `_track_kernel`
(Hermite chains with statically condensed rotations, Zhai's explicit step), the bridge's exact
modal step. The vertical-plane model's crossings on a track run here too (`simulate`: its
wheelsets mirrored, the lateral rows at rest).

Track DOFs, one flat array `w` of rows x n values (n rail nodes x0 + j s), z down, y right
positive (the frame of `_kernel3d`). The first four rows: vertical left rail, vertical right rail,
lateral left rail, lateral right rail (R_Z_LEFT .. R_Y_RIGHT), each a beam on its fasteners
(vertical k_v, c_v; lateral k_l, c_l). Then the supports:

- ballastless (SLAB_ROWS = 5): the vertical slab (SLAB). Off the deck the vertical fasteners of
  both rails stand on it (a beam on the subgrade k_s, c_s), the lateral ones on rigid ground; on
  the deck the fasteners' base is the deck at their rail (the four rail shapes at the node), and
  the slab's deck nodes move with the deck (the mean of the two rails' vertical shapes).
- ballasted (BALLASTED_ROWS = 9): under each rail seat half the sleeper (SLEEPER_LEFT,
  SLEEPER_RIGHT: the rigid sleeper's bounce and roll), on the ballast k_b, c_b, a ballast block
  (BALLAST_LEFT, BALLAST_RIGHT) on the sub-ballast k_s, c_s; the sleeper's lateral motion
  (SLEEPER_LATERAL), on which both rails' lateral fasteners stand, on the ballast's lateral
  k_bl, c_bl. The ground under the sub-ballast and the sleeper's lateral support is rigid off the
  deck and the deck at the rail (laterally: the mean of the two rails' shapes) on it; ballast that
  moves with the deck (`rigid_ballast`) is set to the deck at its rail, and its ballast springs
  join the sleepers to the deck.

On the deck the forces of the lowest springs are the bridge's modal loads.

Per wheel: the rail's z and y at the wheel by Hermite interpolation of its rail's nodal deflections
and (last solved) rotations, plus the irregularities; the rail's lateral velocity in the creepages
linear between the nodes; the wheel's Q and Y onto its rail's nodes as work-equivalent forces and
moments. The modal load is taken at the step's midpoint (1.5 f - 0.5 f-) and held over the step
(`_kernel` module docstring).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eurocheck import kernel_cache
from eurocheck.callee import callee
from eurocheck.ttbi._kernel import _dot, midstep_load, modal_step, zhai_step
from eurocheck.ttbi._kernel3d import RIGHT, Y_LEFT, Z_LEFT, _channels, _csr_force, _deck_points, _rails_at, _take_wheel_forces, _value, _wheel_contact
from eurocheck.ttbi._track_kernel import beam_forces, hermite, two_beam_forces

R_Z_LEFT, R_Z_RIGHT, R_Y_LEFT, R_Y_RIGHT = 0, 1, 2, 3
SLAB = 4  # ballastless
SLEEPER_LEFT, SLEEPER_RIGHT, BALLAST_LEFT, BALLAST_RIGHT, SLEEPER_LATERAL = 4, 5, 6, 7, 8  # ballasted
SLAB_ROWS, BALLASTED_ROWS = 5, 9


@callee
def _integrated(row, lateral_rails, mirrored, ballasted):
    """Whether the kernel integrates track row `row`: the lateral rows (the rails', the sleepers')
    only with `lateral_rails`, the right rail seat's vertical rows only where not `mirrored`."""
    if row == R_Y_LEFT or row == R_Y_RIGHT or (ballasted and row == SLEEPER_LATERAL):
        return lateral_rails
    if row == R_Z_RIGHT or (ballasted and (row == SLEEPER_RIGHT or row == BALLAST_RIGHT)):
        return not mirrored
    return True


@callee
def _bending(w, theta, moments, force_r, n, spacing, EI_vertical, EI_lateral, EI_slab, ballasted, lateral_rails, mirrored,
             reciprocal, upper, no_moments, work_a, work_b):  # fmt: skip
    """Rail bending, both rails of a direction in one elimination (the lateral ones where
    `lateral_rails`; `mirrored`: the left rail alone); the slab's where it has EI, with the left
    rail's in one elimination where `mirrored`."""
    v0, v1, v2 = R_Z_LEFT * n, R_Z_RIGHT * n, (R_Z_RIGHT + 1) * n
    slab0, slab1 = SLAB * n, (SLAB + 1) * n
    slab_bends = not ballasted and EI_slab > 0.0
    if mirrored and slab_bends:
        two_beam_forces(w[v0:v1], w[slab0:slab1], spacing, EI_vertical, EI_slab, reciprocal, upper, moments[v0:v1], no_moments, theta[v0:v1],
                        theta[slab0:slab1], work_a, work_b, force_r[v0:v1], force_r[slab0:slab1])  # fmt: skip
        slab_bends = False
    elif mirrored:
        beam_forces(w[v0:v1], spacing, EI_vertical, reciprocal, upper, moments[v0:v1], theta[v0:v1], work_a, force_r[v0:v1])
    else:
        two_beam_forces(w[v0:v1], w[v1:v2], spacing, EI_vertical, EI_vertical, reciprocal, upper, moments[v0:v1], moments[v1:v2],
                        theta[v0:v1], theta[v1:v2], work_a, work_b, force_r[v0:v1], force_r[v1:v2])  # fmt: skip
    if lateral_rails:
        l0, l1, l2 = R_Y_LEFT * n, R_Y_RIGHT * n, (R_Y_RIGHT + 1) * n
        two_beam_forces(w[l0:l1], w[l1:l2], spacing, EI_lateral, EI_lateral, reciprocal, upper, moments[l0:l1], moments[l1:l2],
                        theta[l0:l1], theta[l1:l2], work_a, work_b, force_r[l0:l1], force_r[l1:l2])  # fmt: skip
    if slab_bends:
        beam_forces(w[slab0:slab1], spacing, EI_slab, reciprocal, upper, no_moments, theta[slab0:slab1], work_a, force_r[slab0:slab1])


@callee
def _row_accelerations(active, n, force_r, inverse_rail_mass, inverse_support_mass, wdd):
    """wdd = force_r / mass on the rows integrated (the support rows' reciprocal masses are zero
    where a mass moves with the deck: set from the modes)."""
    for row in active:
        a = row * n
        if row < 4:
            for j in range(n):
                wdd[a + j] = force_r[a + j] * inverse_rail_mass[j]
        else:
            for j in range(n):
                wdd[a + j] = force_r[a + j] * inverse_support_mass[row - 4, j]


@callee
def _deck_bases(q, qd, node_phi, first, lateral, ballasted, rigid_ballast, base, base_rate, w, wd, n):
    """The deck under the rails at the deck nodes first .. first + n_on - 1 (base (4, n)); the
    slab's deck nodes set to the mean of the two rails' vertical displacements, or the ballast
    that moves with the deck to the deck at its rail."""
    rows = 4 if lateral else 2
    for k in range(node_phi.shape[0]):
        j = first + k
        for c in range(rows):
            base[c, j] = _dot(node_phi[k, c], q)
            base_rate[c, j] = _dot(node_phi[k, c], qd)
        if not ballasted:
            w[SLAB * n + j] = 0.5 * (base[0, j] + base[1, j])
            wd[SLAB * n + j] = 0.5 * (base_rate[0, j] + base_rate[1, j])
        elif rigid_ballast[j]:
            for i in range(2):
                w[(BALLAST_LEFT + i) * n + j] = base[i, j]
                wd[(BALLAST_LEFT + i) * n + j] = base_rate[i, j]


@callee
def _deposit(v, load, h1, h2, h3, h4, force_r, moments):
    """A load on the element from node v to v + 1 as its work-equivalent nodal forces and moments."""
    force_r[v] += h1 * load
    force_r[v + 1] += h3 * load
    moments[v] += h2 * load
    moments[v + 1] += h4 * load


@callee
def _rail_contact(front, speed, lateral_rails, mirrored, u, ud, force_v, ws_offset, ws_dof, b0, r0, irr, irr_x0, irr_dx,
                  e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature,
                  x0, spacing, n, w, wd, theta, force_r, moments, Q, Y, offset, flange, touching, work, rail):  # fmt: skip
    """Every wheel on its rail: contact forces onto the vehicle, Q and Y per wheel, and their
    work-equivalent nodal forces and moments on the rail rows of force_r and moments (module
    docstring). `mirrored`: each right wheel takes its left wheel's contact, and the right rail
    (not integrated) no load."""
    for j in range(ws_offset.size):
        x = front - ws_offset[j]
        dof_y, dof_z, dof_roll, dof_yaw = ws_dof[j, 0], ws_dof[j, 1], ws_dof[j, 2], ws_dof[j, 3]
        zw, yw, phi_w, psi_w = u[dof_z], _value(u, dof_y), _value(u, dof_roll), _value(u, dof_yaw)
        ydw, phid_w, psid_w = _value(ud, dof_y), _value(ud, dof_roll), _value(ud, dof_yaw)
        f = (x - x0) / spacing
        node = min(max(int(math.floor(f)), 0), n - 2)
        xi = f - node
        h1, h2, h3, h4 = hermite(xi, spacing)
        _rails_at(irr, irr_x0, irr_dx, x, rail)
        centre = 0.0
        for i in range(2):
            s = b0[j] if i == RIGHT else -b0[j]
            vz, vy = (R_Z_LEFT + i) * n + node, (R_Y_LEFT + i) * n + node
            own = not (mirrored and i == RIGHT)  # else `work` holds the left wheel's contact
            if lateral_rails:
                y_rail = rail[Y_LEFT + i] + h1 * w[vy] + h2 * theta[vy] + h3 * w[vy + 1] + h4 * theta[vy + 1]
                yd_rail = (1.0 - xi) * wd[vy] + xi * wd[vy + 1]  # linear between the nodes
            else:  # the lateral rows at rest (integrate3d_track)
                y_rail, yd_rail = rail[Y_LEFT + i], 0.0
            centre += 0.5 * y_rail
            if own:
                z_rail = rail[Z_LEFT + i] + h1 * w[vz] + h2 * theta[vz] + h3 * w[vz + 1] + h4 * theta[vz + 1]
                _wheel_contact(i, s, r0[j], speed, zw, yw, phi_w, ydw, phid_w, psi_w, psid_w, z_rail, y_rail, yd_rail,
                               e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature, work)  # fmt: skip
            wh = 2 * j + i
            _take_wheel_forces(work, wh, dof_z, dof_y, dof_roll, dof_yaw, Y, Q, flange, touching, force_v)
            if own:
                _deposit(vz, Q[wh], h1, h2, h3, h4, force_r, moments)
            if lateral_rails:
                _deposit(vy, Y[wh], h1, h2, h3, h4, force_r, moments)
        offset[j] = yw - centre


@callee
def _slab_supports(w, wd, force_r, base, base_rate, first, node_phi, lateral, lateral_rails, mirrored, k_v, c_v, k_l, c_l, k_s, c_s, n, modal, pad):
    """Ballastless: fastener forces on the rails (the lateral ones where `lateral_rails`) and,
    off the deck, on the slab (and the subgrade under it); on the deck the fasteners' forces are
    the modal load (modal, zeroed here). `mirrored`: the right rail's vertical fastener force is
    the left's (the right rail is not integrated). pad (at least 4 rows of n): the fastener
    forces (vertical left, right, lateral left, right), work space.

    Level by level, in loops without branches over the nodes before the deck, on it (first ..
    first + n_on - 1) and after it: the same sums, in the same order, as node by node."""
    last = first + node_phi.shape[0]
    slab = SLAB * n
    for i in range(1 if mirrored else 2):
        vz = (R_Z_LEFT + i) * n
        for j in range(first):
            pad[i, j] = k_v[j] * (w[vz + j] - w[slab + j]) + c_v[j] * (wd[vz + j] - wd[slab + j])
        for j in range(first, last):
            pad[i, j] = k_v[j] * (w[vz + j] - base[i, j]) + c_v[j] * (wd[vz + j] - base_rate[i, j])
        for j in range(last, n):
            pad[i, j] = k_v[j] * (w[vz + j] - w[slab + j]) + c_v[j] * (wd[vz + j] - wd[slab + j])
        for j in range(n):
            force_r[vz + j] -= pad[i, j]
    right = 0 if mirrored else 1
    if lateral_rails:
        for i in range(2):
            vy = (R_Y_LEFT + i) * n
            lo, hi = (first, last) if lateral else (first, first)  # the fasteners on the deck, or on rigid ground
            for j in range(lo):
                pad[2 + i, j] = k_l[j] * (w[vy + j] - 0.0) + c_l[j] * (wd[vy + j] - 0.0)
            for j in range(lo, hi):
                pad[2 + i, j] = k_l[j] * (w[vy + j] - base[2 + i, j]) + c_l[j] * (wd[vy + j] - base_rate[2 + i, j])
            for j in range(hi, n):
                pad[2 + i, j] = k_l[j] * (w[vy + j] - 0.0) + c_l[j] * (wd[vy + j] - 0.0)
            for j in range(n):
                force_r[vy + j] -= pad[2 + i, j]
    for j in range(first):
        force_r[slab + j] += pad[0, j]
        force_r[slab + j] += pad[right, j]
        force_r[slab + j] -= k_s[j] * w[slab + j] + c_s[j] * wd[slab + j]
    for j in range(last, n):
        force_r[slab + j] += pad[0, j]
        force_r[slab + j] += pad[right, j]
        force_r[slab + j] -= k_s[j] * w[slab + j] + c_s[j] * wd[slab + j]
    for m in range(modal.size):
        modal[m] = 0.0
    lateral_load = lateral_rails and lateral
    for j in range(first, last):
        phi = node_phi[j - first]
        for i in range(2):
            pad_v = pad[0 if i == 0 else right, j]
            for m in range(modal.size):
                modal[m] += pad_v * phi[i, m]
            if lateral_load:
                for m in range(modal.size):
                    modal[m] += pad[2 + i, j] * phi[2 + i, m]


@callee
def _ballasted_supports(w, wd, force_r, base, base_rate, first, node_phi, lateral, lateral_rails, mirrored, k_v, c_v, k_l, c_l,
                        k_b, c_b, k_s, c_s, k_bl, c_bl, rigid_ballast, n, modal, pad):  # fmt: skip
    """Ballasted: the fastener, ballast and sub-ballast forces under each rail seat and the
    sleeper's lateral support (module docstring; the lateral ones where `lateral_rails`); on the
    deck the forces of the lowest springs (the ballast springs where the ballast moves with the
    deck) are the modal load (modal, zeroed here). `mirrored`: the right rail seat's forces are the
    left's (its rail, sleeper half and ballast are not integrated). pad (at least 7 rows of n),
    work space: rows 0-1 the seats' fastener forces, 2-3 their ballast forces, 4-5 their
    sub-ballast forces (left, right each), 6 the sleepers' lateral support.

    Level by level (the deck nodes first .. first + n_on - 1): the same sums, in the same order,
    as node by node."""
    last = first + node_phi.shape[0]
    for i in range(1 if mirrored else 2):
        for j in range(n):
            vz, sz, bz = (R_Z_LEFT + i) * n + j, (SLEEPER_LEFT + i) * n + j, (BALLAST_LEFT + i) * n + j
            zb = base[i, j] if first <= j < last else 0.0
            zbd = base_rate[i, j] if first <= j < last else 0.0
            pad_v = k_v[j] * (w[vz] - w[sz]) + c_v[j] * (wd[vz] - wd[sz])
            ballast = k_b[j] * (w[sz] - w[bz]) + c_b[j] * (wd[sz] - wd[bz])
            bottom = k_s[j] * (w[bz] - zb) + c_s[j] * (wd[bz] - zbd)
            force_r[vz] -= pad_v
            force_r[sz] += pad_v - ballast
            force_r[bz] += ballast - bottom  # never read where the ballast moves with the deck
            pad[i, j], pad[2 + i, j], pad[4 + i, j] = pad_v, ballast, bottom
    right = 0 if mirrored else 1
    if lateral_rails:
        lo, hi = (first, last) if lateral else (first, first)  # the sleepers' lateral support on the deck, or on rigid ground
        for j in range(n):
            sy = SLEEPER_LATERAL * n + j
            for i in range(2):
                vy = (R_Y_LEFT + i) * n + j
                pad_l = k_l[j] * (w[vy] - w[sy]) + c_l[j] * (wd[vy] - wd[sy])
                force_r[vy] -= pad_l
                force_r[sy] += pad_l
            yb = 0.5 * (base[2, j] + base[3, j]) if lo <= j < hi else 0.0
            ybd = 0.5 * (base_rate[2, j] + base_rate[3, j]) if lo <= j < hi else 0.0
            side = k_bl[j] * (w[sy] - yb) + c_bl[j] * (wd[sy] - ybd)
            force_r[sy] -= side
            pad[6, j] = side
    for m in range(modal.size):
        modal[m] = 0.0
    lateral_load = lateral_rails and lateral
    for j in range(first, last):
        phi = node_phi[j - first]
        for i in range(2):
            seat = 0 if i == 0 else right
            load = pad[2 + seat, j] if rigid_ballast[j] else pad[4 + seat, j]
            for m in range(modal.size):
                modal[m] += load * phi[i, m]
        if lateral_load:
            side = pad[6, j]
            for m in range(modal.size):
                modal[m] += side * 0.5 * (phi[2, m] + phi[3, m])


@numba.njit(cache=True)
def integrate3d_track(
    omega, zeta, propagator, deck_length, lateral, lateral_rails, mirrored,
    mass, k_indptr, k_indices, k_data, c_indptr, c_indices, c_data, gravity,
    ws_offset, ws_dof, b0, r0,
    e, gamma, radius, y0, dy, c_h, k11, k22, k23, k33, mu, curvature,
    irr, irr_x0, irr_dx,
    speed, x_front0, dt, n_steps, out_every,
    point_v, point_l, channel_dof, channel_coef,
    x0, spacing, reciprocal, upper, inverse_rail_mass, EI_vertical, EI_lateral, k_v, c_v, k_l, c_l,
    ballasted, inverse_support_mass, EI_slab, k_s, c_s, k_b, c_b, k_bl, c_bl, rigid_ballast, on_bridge, first, node_phi,
    q, qd, u, ud, w, wd, theta,
):  # fmt: skip
    """Integrate from the given state (modified in place; theta (rows n) the rails' static
    rotations at the start). `lateral_rails` False leaves the rails' lateral rows and the sleepers'
    lateral row at rest (`track3d.lateral_rails_move`: where no lateral force ever reaches them;
    only with `lateral` False, for it drops the lateral fasteners' load on the deck);
    `mirrored` integrates the left rail seat's vertical rows alone, the right rail seat's being the
    same (`crossing3d.sides_mirror`, `track3d.mirrored_seats`), and leaves the right ones as they
    started (only with `lateral_rails` False and wheelsets without roll and yaw DOFs: the right
    wheel takes the left wheel's contact, `_kernel3d._contact_forces`). Per node j: rail mass
    reciprocals, fastener k_v, c_v (vertical, one rail), k_l, c_l (lateral, one rail);
    inverse_support_mass (rows - 4, n): the reciprocal masses of the support rows (0 where a mass
    moves with the deck); the supports' springs (module
    docstring: k_s, c_s the lowest; k_b, c_b, k_bl, c_bl ballasted only); node_phi (n_on, 4,
    n_modes): the four rail shapes at the deck nodes first .. first + n_on - 1. Returns what
    `_kernel3d.integrate3d` returns."""
    n_m, n_v, n_ws = omega.size, mass.size, ws_offset.size
    n = on_bridge.size
    n_track = w.size
    n_wh = 2 * n_ws
    n_out = n_steps // out_every + 1
    t_out = np.zeros(n_out)
    q_out, y_out = np.zeros((n_wh, n_out)), np.zeros((n_wh, n_out))
    off_out = np.zeros((n_ws, n_out))
    dv_out, av_out = np.zeros((point_v.shape[0], n_out)), np.zeros((point_v.shape[0], n_out))
    dl_out, al_out = np.zeros((point_l.shape[0], n_out)), np.zeros((point_l.shape[0], n_out))
    ch_out = np.zeros((channel_dof.shape[0], n_out))
    flange_count, lift_count = np.zeros(n_wh, dtype=np.int64), np.zeros(n_wh, dtype=np.int64)
    qdd, udd, udd_prev, force_v = np.zeros(n_m), np.zeros(n_v), np.zeros(n_v), np.zeros(n_v)
    wdd, wdd_prev, force_r, moments = np.zeros(n_track), np.zeros(n_track), np.zeros(n_track), np.zeros(n_track)
    no_moments, work_a, work_b = np.zeros(n), np.zeros(n), np.zeros(n)
    base, base_rate, pad = np.zeros((4, n)), np.zeros((4, n)), np.zeros((7, n))  # pad: the supports' work rows
    Q, Y = np.zeros(n_wh), np.zeros(n_wh)
    offset, flange, touching, work = np.zeros(n_ws), np.zeros(n_wh), np.zeros(n_wh), np.zeros(6)
    modal, modal_prev, modal_mid = np.zeros(n_m), np.zeros(n_m), np.zeros(n_m)
    rail = np.zeros(4)
    c_h23 = c_h ** (2.0 / 3.0)
    active = np.zeros(w.size // n, dtype=np.int64)  # the rows integrated
    n_active = 0
    for row in range(w.size // n):
        if _integrated(row, lateral_rails, mirrored, ballasted):
            active[n_active] = row
            n_active += 1
    active = active[:n_active]
    k_out = 0
    for step in range(n_steps + 1):
        t = step * dt
        front = x_front0 + speed * t
        _deck_bases(q, qd, node_phi, first, lateral, ballasted, rigid_ballast, base, base_rate, w, wd, n)
        for i in range(n_v):
            force_v[i] = gravity[i]
        _csr_force(k_indptr, k_indices, k_data, u, force_v)
        _csr_force(c_indptr, c_indices, c_data, ud, force_v)
        for row in active:  # the rows at rest keep their zero forces
            for i in range(row * n, (row + 1) * n):
                force_r[i] = 0.0
                moments[i] = 0.0  # (read on the rails' rows only)
        _rail_contact(front, speed, lateral_rails, mirrored, u, ud, force_v, ws_offset, ws_dof, b0, r0, irr, irr_x0, irr_dx,
                      e, gamma, radius, y0, dy, c_h, c_h23, k11, k22, k23, k33, mu, curvature,
                      x0, spacing, n, w, wd, theta, force_r, moments, Q, Y, offset, flange, touching, work, rail)  # fmt: skip
        for wh in range(n_wh):
            if flange[wh] > 0.0:
                flange_count[wh] += 1
            if touching[wh] == 0.0:
                lift_count[wh] += 1
        _bending(w, theta, moments, force_r, n, spacing, EI_vertical, EI_lateral, EI_slab, ballasted, lateral_rails, mirrored,
                 reciprocal, upper, no_moments, work_a, work_b)  # fmt: skip
        if ballasted:
            _ballasted_supports(w, wd, force_r, base, base_rate, first, node_phi, lateral, lateral_rails, mirrored, k_v, c_v, k_l, c_l,
                                k_b, c_b, k_s, c_s, k_bl, c_bl, rigid_ballast, n, modal, pad)  # fmt: skip
        else:
            _slab_supports(w, wd, force_r, base, base_rate, first, node_phi, lateral, lateral_rails, mirrored, k_v, c_v, k_l, c_l, k_s, c_s, n, modal, pad)
        for i in range(n_v):
            udd[i] = force_v[i] / mass[i]
        _row_accelerations(active, n, force_r, inverse_rail_mass, inverse_support_mass, wdd)
        if step % out_every == 0 and k_out < n_out:
            for m in range(n_m):  # the modal accelerations are output only
                qdd[m] = modal[m] - 2.0 * zeta[m] * omega[m] * qd[m] - omega[m] * omega[m] * q[m]
            t_out[k_out] = t
            q_out[:, k_out], y_out[:, k_out], off_out[:, k_out] = Q, Y, offset
            _deck_points(point_v, q, qdd, dv_out, av_out, k_out)
            _deck_points(point_l, q, qdd, dl_out, al_out, k_out)
            _channels(udd, channel_dof, channel_coef, ch_out, k_out)
            k_out += 1
        if step == n_steps:
            break
        midstep_load(modal, modal_prev, modal_mid, step == 0)
        modal_step(q, qd, modal_mid, modal_mid, propagator)
        zhai_step(u, ud, udd, udd_prev, dt, step == 0)
        for row in active:  # the others stay as they started
            a, b = row * n, (row + 1) * n
            zhai_step(w[a:b], wd[a:b], wdd[a:b], wdd_prev[a:b], dt, step == 0)
    return (t_out[:k_out], q_out[:, :k_out], y_out[:, :k_out], off_out[:, :k_out], dv_out[:, :k_out], av_out[:, :k_out],
            dl_out[:, :k_out], al_out[:, :k_out], ch_out[:, :k_out], flange_count, lift_count)  # fmt: skip


kernel_cache.refresh(integrate3d_track)  # before any cached kernel of this module loads
