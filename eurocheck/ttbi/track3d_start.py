"""The vehicle's start state on the 3D model's two-rail track (`eurocheck.ttbi.track3d`).

Start (`start_on_track`): the track deflected under the wheels' forces at rest (Q and Y of each
wheel in the vehicle's start state, the creep forces at the run's speed with every velocity zero,
as the kernel's first step evaluates them), on rigid ground (every wheel starts on the approach),
carried along at the train's speed (`track3d.static_track_3d`: each node's inertia -m V^2 w'' and
the dampers' forces in the train's frame; the kernel starts every node at -V dw/dx); each wheelset moved
with its rails (bounce by the mean of its two rails' deflections, roll by their difference over
2 b0, sway by the mean lateral deflection, the treads' approach kept where the rails spread) and
the vehicle re-seated on them (static_state_3d, or in a curve steady_curving_state and a Newton
on the deflected rails themselves, or a continuation to them where Newton alone finds no state),
repeated until the rails no longer move.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from eurocheck.ttbi._track_kernel3d import R_Y_LEFT, R_Z_LEFT
from eurocheck.ttbi.errors3d import TTBI3DError
from eurocheck.ttbi.states3d import contacts_at_rest, continuation, static_state_3d, steady_curving_state, wheelset_newton, wheelset_values
from eurocheck.ttbi.track3d import Track3D, Track3DError, rail_at, static_track_3d


def wheel_forces_at_rest(vehicle, contact, u: np.ndarray, speed: float, curvature: float, rails: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Q (down) and Y (right) per wheel in the state u with every velocity zero, the creep forces
    at `speed` (as the kernel evaluates them) [N]; on the rails' displacements `rails` (n_ws, 4:
    z left, z right, y left, y right at each wheelset [m]), None: level, undisplaced rails."""
    sides = contacts_at_rest(vehicle, contact, wheelset_values(vehicle, u), speed=speed, curvature=curvature, rails=rails)
    return -sides[:, :, 1].reshape(-1), -sides[:, :, 0].reshape(-1)


def _rails_at_wheelsets(track: Track3D, w: np.ndarray, theta: np.ndarray, wheel_x: np.ndarray) -> np.ndarray:
    """(n_ws, 4): the rails' z left, z right, y left, y right at each wheelset [m]."""
    return np.array([[rail_at(track, w, theta, row, x) for row in range(4)] for x in wheel_x])


def _steady_on_rails(vehicle, contact, loads: np.ndarray, u: np.ndarray, rails: np.ndarray, speed: float, curvature: float,
                     iterations: int = 30, tolerance: float = 1e-12) -> np.ndarray:  # fmt: skip
    """loads - K u + contact(u on `rails`) = 0 on every DOF, the contact at rest, by
    states3d.wheelset_newton (the scheme of steady_curving_state, on displaced rails)."""

    def wheelset_forces(Q):
        sides = contacts_at_rest(vehicle, contact, Q, speed=speed, curvature=curvature, rails=rails)
        return sides[:, 0] + sides[:, 1]

    try:
        return wheelset_newton(vehicle, loads, u, wheelset_forces, iterations, tolerance, "no steady state of the vehicle on the deflected track found")
    except TTBI3DError as exc:
        raise Track3DError(str(exc)) from exc


def _rail_shift(vehicle, contact, track: Track3D, w: np.ndarray, theta: np.ndarray, wheel_x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Delta: the wheelset DOFs' move (bounce, roll, sway) that keeps every tread's approach of the
    state v on level rails on the deflected rails w, theta (module docstring); zero elsewhere."""
    grid = contact.y0 + contact.dy * np.arange(contact.e.shape[2])
    shift = np.zeros(v.size)
    for j, (dy, dz, droll, _) in enumerate(vehicle.wheelset_dofs):
        z = [rail_at(track, w, theta, R_Z_LEFT + i, wheel_x[j]) for i in range(2)]
        y = [rail_at(track, w, theta, R_Y_LEFT + i, wheel_x[j]) for i in range(2)]
        y_w = float(v[dy]) if dy >= 0 else 0.0
        sway = 0.5 * (y[0] + y[1]) if dy >= 0 else 0.0
        # the tread's approach e(y_w - y_rail) changes where the rail moves sideways: take it out
        t = [z[i] - (np.interp(y_w + sway - y[i], grid, contact.e[i, 0]) - np.interp(y_w, grid, contact.e[i, 0])) for i in range(2)]
        if droll >= 0:
            shift[dz] = 0.5 * (t[0] + t[1])
            shift[droll] = (t[1] - t[0]) / (2.0 * vehicle.b0[j])
        else:
            shift[dz] = 0.5 * (t[0] + t[1])
        if dy >= 0:
            shift[dy] = sway
    return shift


def start_on_track(vehicle, contact, track: Track3D, wheel_x: np.ndarray, loads: np.ndarray, u: np.ndarray, speed: float, curvature: float,
                   reseat: bool = True, moving: bool = True, iterations: int = 40, tolerance: float = 1e-12) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The vehicle's start state and the track's static deflection and rotations under it.

    u: the state on level, undisplaced rails under `loads` (gravity, or the curve's loads). The
    track takes the wheels' forces at rest (`wheel_forces_at_rest`); the wheelsets move with
    their rails by Delta (`_rail_shift`). With `reseat` the vehicle is re-seated on the deflected
    rails: in v = u - Delta the contact is that of level rails, so v is the level-rail state under
    loads - K Delta (states3d.static_state_3d, or steady_curving_state in a curve); repeated
    until Delta changes by less than `tolerance` [m] (the rails' deflection hardly depends on it;
    each pass shrinks the change by about 4 in a curve on the ballasted track, where the sleepers
    sway too: some 20 passes there, a few on the slab).
    In a curve the result is then polished on the deflected rails themselves (`_curving_on_track`).
    Without `reseat` (a given initial state) u is only moved by Delta. `moving`: the deflection
    carried along at `speed` (static_track_3d), else the static one."""
    K = vehicle.stiffness.tocsr()
    v = np.array(u, dtype=float)
    shift = np.zeros_like(v)
    for _ in range(iterations):
        Q, Y = wheel_forces_at_rest(vehicle, contact, v, speed, curvature)
        w, theta = static_track_3d(track, wheel_x, Q, Y, speed if moving else 0.0)
        new_shift = _rail_shift(vehicle, contact, track, w, theta, wheel_x, v)
        converged = np.max(np.abs(new_shift - shift)) < tolerance
        shift = new_shift
        if converged or not reseat:
            if reseat and curvature != 0.0:
                return _curving_on_track(vehicle, contact, track, wheel_x, loads, v + shift, w, theta, speed, curvature, moving, np.array(u, dtype=float))
            return v + shift, w, theta
        shifted = loads - K @ shift
        if curvature == 0.0:
            v = static_state_3d(dataclasses.replace(vehicle, gravity=shifted), contact)
        else:
            v = steady_curving_state(vehicle, contact, shifted, curvature, v)
    raise Track3DError("no static state of the vehicle on the deflected track found")


def _curving_on_track(vehicle, contact, track: Track3D, wheel_x, loads, u, w, theta, speed, curvature, moving, level_state, iterations=40, tolerance=1e-10):
    """In a curve: the start of `start_on_track` polished on the deflected rails themselves (the
    two rails spread apart under the curving forces, which moving the wheelset cannot follow on
    both): Newton on the vehicle on the rails of the last track solve (`_steady_on_rails`), the
    track again under the new wheel forces, until the rails move by less than `tolerance` [m]
    (each pass shrinks the move by about 2.3 on the ballasted track, whose sleepers sway: some 15
    passes there). Where Newton finds no state on the new rails from the re-seated vehicle (the
    full HSLM-A3 on the slab track in a 5000 m curve with 100 mm cant at 300 km/h), the rails are
    moved there by continuation from the last rails on which it did (`_continued_on_rails`), the
    first of them the level rails, on which `level_state` is the steady state."""
    solved = (np.zeros((wheel_x.size, 4)), level_state)
    for _ in range(iterations):
        rails = _rails_at_wheelsets(track, w, theta, wheel_x)
        try:
            u = _steady_on_rails(vehicle, contact, loads, u, rails, speed, curvature)
        except (Track3DError, np.linalg.LinAlgError):
            u = _continued_on_rails(vehicle, contact, loads, *solved, rails, speed, curvature)
        solved = (rails, u)
        Q, Y = wheel_forces_at_rest(vehicle, contact, u, speed, curvature, rails)
        w, theta = static_track_3d(track, wheel_x, Q, Y, speed if moving else 0.0)
        if np.max(np.abs(_rails_at_wheelsets(track, w, theta, wheel_x) - rails)) < tolerance:
            return u, w, theta
    raise Track3DError("no steady curving state of the vehicle on the deflected track found")


def _continued_on_rails(vehicle, contact, loads, rails_from, u_from, rails_to, speed, curvature):
    """`_steady_on_rails` on rails_to by continuation (states3d.continuation) from u_from, the
    state on rails_from: the rails moved by the fraction t from 0 to 1."""

    def solve(t, u):
        return _steady_on_rails(vehicle, contact, loads, u, rails_from + t * (rails_to - rails_from), speed, curvature)

    def stalled(t, exc):
        return f"no steady state of the vehicle on the deflected track found: the continuation from the last rails solved stalled at {100 * t:.0f} % of the way ({exc})"

    try:
        return continuation(solve, u_from, stalled)
    except TTBI3DError as exc:
        raise Track3DError(str(exc)) from exc
