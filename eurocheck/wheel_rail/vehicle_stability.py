"""Hunting of a whole 3D vehicle on straight track: eigenvalues of the linearised equations over speed.

The bodies and suspensions are those of eurocheck.ttbi.vehicles_3d (any catalogue or custom
VehicleTrain); at every wheelset the linear wheel-rail forces of wheelset.py act on its lateral
shift and yaw (Wickens' creep terms, the gravitational stiffness W eps / b0 and Kalker's spin terms,
wheelset.creep_matrices), in the SAE frame of vehicles_3d (x forward, y right, z down).

Reductions [assumed, the usual linear stability model, Wickens (2003), ch. 3 [verify chapter]]:
- Only sway, roll and yaw are kept. For a vehicle symmetric about its centre plane the
  vertical DOFs (bounce, pitch) do not couple to them in K or C (vertical_coupling measures it; 0
  for the catalogue vehicles), so on straight smooth track they decouple exactly.
- The wheelset's roll (and bounce) are held: on rigid rails they follow the lateral shift through
  the contact geometry (roll = sigma y, sigma of order lam / b0); that kinematic roll, felt by the
  primary springs, is left out.
- Gravity's pendulum stiffness of the sprung bodies is not in K (as in vehicles_3d).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.signal import find_peaks

from eurocheck.wheel_rail.constants import tread_constants_at
from eurocheck.wheel_rail.creep import creep_coefficients
from eurocheck.wheel_rail.geometry import ContactTable
from eurocheck.wheel_rail.hertz import POISSON_RATIO, YOUNG_MODULUS, hertz_contact, relative_curvatures
from eurocheck.wheel_rail.wheelset import StabilityError, SuspendedWheelset, creep_forces_on_wheelset, creep_matrices

#: Transverse crown radius of a 60E1 / UIC60 head [m] (EN 13674-1 nominal 300 mm; the shipped
#: 60E1 CSV has it within 0.5 %, docs/wheel-rail-contact.md).
RAIL_CROWN_RADIUS = 0.300


@dataclass(frozen=True)
class WheelsetContact:
    """Linearised wheel-rail contact of one wheelset: conicity lam [-], contact angle parameter eps [-],
    r0, b0 [m], Kalker f11, f22 [N], f23 [N*m], f33 [N*m^2] per wheel, axle load W [N]."""

    lam: float
    r0: float
    b0: float
    f11: float
    f22: float
    f23: float = 0.0
    f33: float = 0.0
    eps: float = 0.0
    W: float = 0.0

    def as_wheelset(self) -> SuspendedWheelset:
        """The same contact in wheelset.py's form (no mass, no springs)."""
        return SuspendedWheelset(0.0, 0.0, 0.0, 0.0, self.f11, self.f22, self.r0, self.b0, self.lam, self.W, self.eps, self.f23, self.f33)


def conical_contact(lam: float, W: float, r0: float, b0: float, eps: float = 0.0, spin: bool = False,
                    rail_crown_radius: float = RAIL_CROWN_RADIUS, E: float = YOUNG_MODULUS, nu: float = POISSON_RATIO) -> WheelsetContact:
    """A conical tread (straight generatrix) on a rail head of crown radius R [m] under the static load W/2 per wheel.

    Hertz (hertz.py) and Kalker's linear theory (creep.py). lam [-], W [N] axle load, r0, b0 [m],
    eps [-] contact angle parameter (gravitational stiffness), spin: include f23, f33; E [Pa], nu [-].
    """
    A, B = relative_curvatures(r0, 0.0, 0.0, 1.0 / rail_crown_radius)
    ellipse = hertz_contact(A, B, 0.5 * W, E, nu)
    f = creep_coefficients(ellipse.a, ellipse.b, nu, E / (2.0 * (1.0 + nu)))
    return WheelsetContact(lam, r0, b0, f.f11, f.f22, f.f23 if spin else 0.0, f.f33 if spin else 0.0, eps, W)


def table_contact(table: ContactTable, W: float, amplitude: float | None = None, spin: bool = False,
                  E: float = YOUNG_MODULUS, nu: float = POISSON_RATIO) -> WheelsetContact:
    """A ContactTable linearised at y = 0 (amplitude None) or by its equivalent conicity at `amplitude` [m].

    lam = d(delta_r)/dy / 2 at 0 (or ContactTable.equivalent_conicity); eps = b0 d(gamma_L - gamma_R)/dy / 2
    at 0 (Wickens' contact angle parameter, wheelset.py); Kalker's coefficients of the centred tread
    (constants.tread_constants_at) at the static wheel load W/2 [N]. The table must contain y = 0.
    """
    k = int(np.argmin(np.abs(table.y)))
    if abs(table.y[k]) > 1e-12 or k in (0, table.y.size - 1):
        raise ValueError("the contact table must hold y = 0 with a shift on either side")
    dy = table.y[k + 1] - table.y[k - 1]
    slope = lambda values: float((values[k + 1] - values[k - 1]) / dy)  # noqa: E731
    lam = abs(slope(table.delta_r)) / 2.0 if amplitude is None else table.equivalent_conicity(amplitude)
    eps = table.b0 * abs(slope(table.gamma_L - table.gamma_R)) / 2.0
    _, _, _, f11, f22, f23, f33 = tread_constants_at(table, "L", k, 0.5 * W, E, nu)
    f23, f33 = (float(f23), float(f33)) if spin else (0.0, 0.0)
    return WheelsetContact(lam, table.r0, table.b0, float(f11), float(f22), f23, f33, eps, W)


@dataclass(frozen=True, eq=False)
class StabilityModel:
    """Linear lateral model: mass vector, K and C on the kept DOFs [SI], per kept DOF its (body, freedom),
    per wheelset its (y, yaw) positions in the kept vector and its contact."""

    mass: np.ndarray
    K: np.ndarray
    C: np.ndarray
    dof_labels: tuple[tuple[str, str], ...]
    wheelset_dofs: np.ndarray
    contacts: tuple[WheelsetContact, ...]


def vertical_coupling(matrices) -> float:
    """Largest |K| or |C| entry between the vertical (bounce, pitch) and the lateral DOFs, relative to the largest entry [-]."""
    v, h = matrices.dofs.vertical, matrices.dofs.lateral
    return max(np.abs(A[np.ix_(v, h)]).max() / np.abs(A).max() for A in (matrices.K, matrices.C) if np.abs(A).max() > 0)


def static_axle_loads(vehicle) -> np.ndarray:
    """Static axle load [N] of every wheelset, front to back (vehicles_3d statics on rigid rails)."""
    return vehicle.static_wheel_loads_per_rail().sum(axis=1)


def stability_model(vehicle, contacts, held: tuple[int, ...] = ()) -> StabilityModel:
    """The linear lateral model of `vehicle` (a VehicleTrain with lateral freedoms).

    contacts: one WheelsetContact for every wheelset, or a callable W [N] -> WheelsetContact applied
    to the static axle loads. held: body indices whose sway, roll and yaw are clamped (a rigid ground).
    """
    m = vehicle.matrices_3d()
    d = m.dofs
    wheels = list(vehicle.wheels)
    if callable(contacts):
        contacts = [contacts(float(W)) for W in static_axle_loads(vehicle)]
    if len(contacts) != len(wheels):
        raise ValueError(f"{len(contacts)} contacts for {len(wheels)} wheelsets")
    if any(d.y[w] < 0 or d.yaw[w] < 0 for w in wheels):
        raise ValueError("every wheelset needs a lateral and a yaw freedom (a 3D vehicle)")
    removed = set(d.roll[wheels].tolist()) | {int(getattr(d, f)[b]) for b in held for f in ("y", "roll", "yaw")}
    kept = np.array([j for j in d.lateral if j not in removed], dtype=np.int64)
    position = {int(j): n for n, j in enumerate(kept)}
    labels = {}
    for b, body in enumerate(vehicle.bodies):
        for name, j in d.of(b).items():
            labels[j] = (body.name, name)
    ws_dofs = np.array([[position[int(d.y[w])], position[int(d.yaw[w])]] for w in wheels], dtype=np.int64)
    return StabilityModel(m.mass[kept], m.K[np.ix_(kept, kept)], m.C[np.ix_(kept, kept)],
                          tuple(labels[int(j)] for j in kept), ws_dofs, tuple(contacts))  # fmt: skip


def system_matrices(model: StabilityModel, V: float) -> tuple[np.ndarray, np.ndarray]:
    """Damping and stiffness [SI] of suspensions plus wheel-rail contact at speed V [m/s]."""
    C, K = model.C.copy(), model.K.copy()
    for (jy, jpsi), contact in zip(model.wheelset_dofs, model.contacts):
        C_ws, K_ws = creep_matrices(contact.as_wheelset(), V)
        block = np.ix_([jy, jpsi], [jy, jpsi])
        C[block] += C_ws
        K[block] += K_ws
    return C, K


def state_matrix(model: StabilityModel, V: float) -> np.ndarray:
    """First-order system matrix of [q, q'] at V [m/s]."""
    C, K = system_matrices(model, V)
    n = model.mass.size
    return np.block([[np.zeros((n, n)), np.eye(n)], [-K / model.mass[:, None], -C / model.mass[:, None]]])


def largest_real_part(model: StabilityModel, V: float) -> float:
    """Largest real part [1/s] of the eigenvalues at V [m/s] (scipy.linalg.eigvals: no vectors, for the scan)."""
    return float(scipy.linalg.eigvals(state_matrix(model, V), check_finite=False).real.max())


def least_damped(model: StabilityModel, V: float) -> tuple[complex, np.ndarray]:
    """The eigenvalue [1/s] of largest real part at V [m/s] (scipy.linalg.eig) and its displacement shape."""
    values, vectors = scipy.linalg.eig(state_matrix(model, V))
    k = int(np.argmax(values.real))
    return complex(values[k]), vectors[: model.mass.size, k]


def natural_frequencies(model: StabilityModel, V: float) -> np.ndarray:
    """Damped frequencies [Hz] of the oscillatory eigenvalues at V [m/s], ascending (one per conjugate pair)."""
    values = scipy.linalg.eigvals(state_matrix(model, V))
    return np.sort(values.imag[values.imag > 1e-9]) / (2.0 * math.pi)


def body_shares(model: StabilityModel, shape: np.ndarray) -> dict[str, float]:
    """Each body's share [-] of the mode's kinetic energy (sum m |q|^2 over its DOFs), summing to 1."""
    energy = model.mass * np.abs(shape) ** 2
    shares: dict[str, float] = {}
    for (body, _), e in zip(model.dof_labels, energy):
        shares[body] = shares.get(body, 0.0) + float(e)
    total = sum(shares.values())
    return {body: e / total for body, e in sorted(shares.items(), key=lambda item: -item[1])}


@dataclass(frozen=True)
class VehicleCriticalSpeed:
    """Critical speed [m/s] where the least damped eigenvalue crosses zero, the hunting frequency [Hz] there,
    the body with the largest share of the mode's kinetic energy and every body's share [-]."""

    speed: float
    frequency: float
    dominant_body: str
    shares: dict[str, float]


def critical_speed(model: StabilityModel, v_min: float = 1.0, v_max: float = 200.0, samples: int = 80) -> VehicleCriticalSpeed:
    """Lowest speed [m/s] in [v_min, v_max] where the largest real part turns positive (a scan, then Brent's method)."""
    growth = lambda v: largest_real_part(model, v)  # noqa: E731
    speeds = np.geomspace(v_min, v_max, samples)
    signs = np.array([growth(v) for v in speeds]) > 0
    if signs[0]:
        raise StabilityError(f"already unstable at {v_min} m/s")
    if not signs.any():
        raise StabilityError(f"no stability boundary between {v_min} and {v_max} m/s")
    k = int(np.argmax(signs))
    V = float(brentq(growth, speeds[k - 1], speeds[k], xtol=1e-9, rtol=1e-12))
    value, shape = least_damped(model, V)
    shares = body_shares(model, shape)
    return VehicleCriticalSpeed(V, abs(value.imag) / (2.0 * math.pi), next(iter(shares)), shares)


def simulate(model: StabilityModel, V: float, t_end: float, y0: float = 1.0e-3, samples: int = 8001,
             shape: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Release the vehicle from rest, the front wheelset shifted y0 [m], and integrate to t_end [s]
    (solve_ivp, DOP853): time [s], q (n, samples). `shape` (a mode shape, complex) releases the
    vehicle in its real part instead, scaled to y0 at its largest wheelset shift, so that one mode
    dominates from the start.

    The wheel-rail forces are evaluated wheel by wheel (wheelset.creep_forces_on_wheelset), the
    suspensions through the assembled K and C: a route independent of system_matrices' contact part.
    """
    n = model.mass.size

    def rhs(_t, state):
        q, qd = state[:n], state[n:]
        force = -model.K @ q - model.C @ qd
        for (jy, jpsi), contact in zip(model.wheelset_dofs, model.contacts):
            lateral, moment = creep_forces_on_wheelset(contact.as_wheelset(), V, np.array([q[jy], q[jpsi], qd[jy], qd[jpsi]]))
            force[jy] += lateral
            force[jpsi] += moment
        return np.concatenate([qd, force / model.mass])

    start = np.zeros(2 * n)
    if shape is None:
        start[model.wheelset_dofs[0, 0]] = y0
    else:
        real = np.real(shape)
        start[:n] = y0 * real / np.abs(real[model.wheelset_dofs[:, 0]]).max()
    t = np.linspace(0.0, t_end, samples)
    sol = solve_ivp(rhs, (0.0, t_end), start, t_eval=t, method="DOP853", rtol=1e-8, atol=1e-13)
    if not sol.success:
        raise StabilityError(f"vehicle time integration failed at {V:.3f} m/s: {sol.message}")
    return sol.t, sol.y[:n]


def time_domain_growth_rate(model: StabilityModel, V: float, frequency: float, periods: float = 40.0,
                            shape: np.ndarray | None = None) -> float:
    """Growth rate [1/s] of the lateral motion after release (simulate): a line through log(peaks) of the
    wheelset with the largest late motion, over the second half of `periods` oscillations at
    `frequency` [Hz] (the hunting frequency near onset)."""
    t, q = simulate(model, V, periods / frequency, samples=int(periods * 100) + 1, shape=shape)
    late = t >= 0.5 * t[-1]
    lateral = np.abs(q[model.wheelset_dofs[:, 0]][:, late])
    y = lateral[int(np.argmax(lateral.max(axis=1)))]
    peaks, _ = find_peaks(y)
    if peaks.size < 4:
        raise StabilityError(f"too few oscillation peaks at {V:.3f} m/s to read a growth rate")
    return float(np.polyfit(t[late][peaks], np.log(y[peaks]), 1)[0])


def time_domain_critical_speed(model: StabilityModel, low: float, high: float, frequency: float, rtol: float = 1e-4,
                               shape: np.ndarray | None = None) -> float:
    """Speed [m/s] in [low, high] where the simulated growth rate changes sign (Brent's method)."""
    growth = lambda v: time_domain_growth_rate(model, v, frequency, shape=shape)  # noqa: E731
    if growth(low) * growth(high) > 0:
        raise StabilityError(f"the simulated growth rate does not change sign between {low:.2f} and {high:.2f} m/s")
    return float(brentq(growth, low, high, rtol=rtol))

