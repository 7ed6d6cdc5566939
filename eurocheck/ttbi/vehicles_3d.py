"""Rail vehicles in three dimensions: the linear mass, stiffness and damping of a VehicleTrain.

One description serves both planes. A body moves laterally (y) when `lateral` is set, always
vertically (z), and rolls, pitches or yaws where it has the inertia about that axis; the
vertical-plane vehicle is the same vehicle with no lateral, roll or yaw freedom, and its
matrices are the restriction of these to the bounce and pitch DOFs (`VehicleMatrices.vertical`).

Axes: x forward (direction of travel), y to the right, z down (as the bridge); roll phi about x,
pitch theta about y, yaw psi about z. A point of a body at s ahead of its centre of gravity, e to
the right and a above it moves (small rotations)
    u_x = -e psi,   u_y = y + s psi + a phi,   u_z = z + e phi - s theta.
The bodies have no longitudinal freedom (the train's advance is prescribed), so the pitch term
-a theta of u_x is left out: with the carbody free in x it would be cancelled by the body's own
longitudinal shift, and keeping it without that freedom would stiffen pitch artificially. The
longitudinal springs therefore act in yaw only (k_x b^2 per pair).

Every suspension stage is a pair of springs at +-b (its `semi_spacing`), half of each stage
stiffness and damping per side, so the vertical pair gives bounce k_z, pitch k_z l^2 and roll
k_z b^2, and the lateral pair, at its height above each centre of gravity, couples sway and roll.
Gravity's roll (pendulum) stiffness -m g h is not in K [assumed: small against k_z b^2 here].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
# scipy.sparse is imported in the functions that use it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call them.

G = 9.81  # [m/s2]
#: Wheel radius of a vehicle whose wheelsets give no centre height: the TTBI contact's [assumed].
NOMINAL_WHEEL_RADIUS = 0.43
#: Order of a body's DOFs in the 3D vector (those it has).
FREEDOMS = ("y", "z", "roll", "pitch", "yaw")
#: Half the lateral distance between the two wheel-rail contact points [m]: wheel rolling-circle
#: span 1493 mm (CRH6 EMU, Hindawi Adv. Civ. Eng. 2020, 4515319, Table 1) [assumed for every
#: standard-gauge vehicle].
CONTACT_SEMI_SPACING = 0.7465


@dataclass(frozen=True, eq=False)
class DofMap:
    """Index of each body's DOF in the 3D vector, per freedom (-1 where the body lacks it)."""

    y: np.ndarray
    z: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    yaw: np.ndarray
    size: int

    @property
    def vertical(self) -> np.ndarray:
        """The bounce and pitch DOFs, body by body (bounce first): the vertical-plane vector."""
        pairs = np.column_stack([self.z, self.pitch]).ravel()
        return pairs[pairs >= 0]

    @property
    def lateral(self) -> np.ndarray:
        """Sway, roll and yaw DOFs: those the vertical-plane vehicle lacks, in 3D order."""
        return np.setdiff1d(np.arange(self.size), self.vertical)

    def of(self, body: int) -> dict[str, int]:
        return {name: int(getattr(self, name)[body]) for name in FREEDOMS if getattr(self, name)[body] >= 0}

    def wheel_dofs(self, wheels) -> dict[str, np.ndarray]:
        """Per freedom, the DOF of each wheelset in `wheels` (front to back; -1 where absent)."""
        index = np.asarray(wheels, dtype=np.int64)
        return {name: getattr(self, name)[index] for name in FREEDOMS}


@dataclass(frozen=True, eq=False)
class VehicleMatrices:
    """Linear 3D vehicle: diagonal mass [kg, kg m2], stiffness K and damping C [SI], the DOF map,
    and the spring elements they are assembled from (K = B^T diag(k) B, C = B^T diag(c) B):
    one row of B per spring, its elongation per unit DOF displacement, with `labels` naming them."""

    mass: np.ndarray
    K: np.ndarray
    C: np.ndarray
    dofs: DofMap
    B: np.ndarray
    k: np.ndarray
    c: np.ndarray
    labels: tuple[str, ...]

    def vertical(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass vector, K and C restricted to the bounce and pitch DOFs (the vertical-plane model)."""
        v = self.dofs.vertical
        return self.mass[v], self.K[np.ix_(v, v)], self.C[np.ix_(v, v)]


def dof_map(bodies) -> DofMap:
    """Number the DOFs body by body in the order of FREEDOMS."""
    index = {name: [] for name in FREEDOMS}
    n = 0
    for body in bodies:
        present = {"y": body.lateral, "z": True, "roll": body.roll_inertia > 0, "pitch": body.inertia > 0, "yaw": body.yaw_inertia > 0}
        for name in FREEDOMS:
            index[name].append(n if present[name] else -1)
            n += present[name]
    return DofMap(*(np.array(index[name], dtype=np.int64) for name in FREEDOMS), size=n)


def mass_vector(bodies, dofs: DofMap) -> np.ndarray:
    mass = np.zeros(dofs.size)
    for i, body in enumerate(bodies):
        values = {"y": body.mass, "z": body.mass, "roll": body.roll_inertia, "pitch": body.inertia, "yaw": body.yaw_inertia}
        for name, value in values.items():
            j = getattr(dofs, name)[i]
            if j >= 0:
                mass[j] = value
    return mass


def point_motion(body_index: int, dofs: DofMap, s: float, e: float, a: float) -> dict[str, dict[int, float]]:
    """Coefficients of a body's DOFs in u_x, u_y, u_z of its point s ahead, e right, a above the
    centre of gravity [m] (module docstring), as {direction: {dof: coefficient}}."""
    terms = {"x": [("yaw", -e)], "y": [("y", 1.0), ("yaw", s), ("roll", a)], "z": [("z", 1.0), ("roll", e), ("pitch", -s)]}
    motion = {}
    for direction, parts in terms.items():
        row = {}
        for name, coefficient in parts:
            j = int(getattr(dofs, name)[body_index])
            if j >= 0 and coefficient != 0.0:
                row[j] = row.get(j, 0.0) + coefficient
        motion[direction] = row
    return motion


def point_row(bodies, dofs: DofMap, body_index: int, at: float, e: float, height: float, direction: str) -> np.ndarray:
    """Motion in `direction` ("x", "y" or "z") of the point of body `body_index` at offset `at`
    behind the first wheelset [m], e to the right [m] and `height` above top of rail [m], per
    unit DOF displacement: a row such that u = row @ q (for carbody accelerations, spring ends)."""
    body = bodies[body_index]
    s = body.offset - at  # offsets grow backwards: a point at a smaller offset lies ahead
    row = np.zeros(dofs.size)
    for j, coefficient in point_motion(body_index, dofs, s, e, height - body.cg_height)[direction].items():
        row[j] += coefficient
    return row


def _relative_row(bodies, dofs, spring, direction: str, e: float) -> np.ndarray:
    """Elongation of one spring of a pair per unit DOF: upper point's motion minus lower point's."""
    upper = point_row(bodies, dofs, spring.upper, spring.upper_at, e, spring.height, direction)
    return upper - point_row(bodies, dofs, spring.lower, spring.lower_at, e, spring.height, direction)


def _roll_row(dofs, spring) -> np.ndarray:
    row = np.zeros(dofs.size)
    for body_index, sign in ((spring.upper, 1.0), (spring.lower, -1.0)):
        j = dofs.roll[body_index]
        if j >= 0:
            row[j] += sign
    return row


def spring_elements(bodies, suspensions, dofs: DofMap):
    """Rows of B with their stiffness and damping: per suspension stage the left and right springs
    in x, y, z (half the stage values each) and the anti-roll bar; zero elements are skipped."""
    rows, k, c, labels = [], [], [], []
    for n, spring in enumerate(suspensions):
        per_direction = {"x": (spring.stiffness_x, spring.damping_x), "y": (spring.stiffness_y, spring.damping_y), "z": (spring.stiffness, spring.damping)}
        for direction, (stiffness, damping) in per_direction.items():
            if stiffness == 0.0 and damping == 0.0:
                continue
            for side, e in (("left", -spring.semi_spacing), ("right", spring.semi_spacing)):
                rows.append(_relative_row(bodies, dofs, spring, direction, e))
                k.append(0.5 * stiffness)
                c.append(0.5 * damping)
                labels.append(f"suspension {n} {direction} {side}")
        if spring.roll_stiffness != 0.0:
            rows.append(_roll_row(dofs, spring))
            k.append(spring.roll_stiffness)
            c.append(0.0)
            labels.append(f"suspension {n} anti-roll bar")
    B = np.array(rows) if rows else np.zeros((0, dofs.size))
    return B, np.array(k), np.array(c), tuple(labels)


def curve_strains(bodies, suspensions) -> np.ndarray:
    """Elongation of each spring element of `spring_elements` (same order) per unit curvature
    [m / (1/m)] when every body sits undisplaced in its own track-following frame on a curve of
    curvature 1/R (positive to the right): the frames of bodies at different places along the
    curve are shifted and turned against each other (docs/vehicles-3d.md, "Steady curving").

    Seen from the curve's tangent frame at the spring, a body whose centre lies d = (spring offset
    - body offset) ahead of it has its centre line (the tangent at its centre) d^2 / (2 R) towards
    the outside and its heading turned by d / R: a lateral spring's ends are apart by
    -(d_upper^2 - d_lower^2) / (2 R), a longitudinal spring's at e to the right by
    -e (d_upper - d_lower) / R (u_x = -e psi). Vertical springs and anti-roll bars: none.
    """
    strains = []
    for spring in suspensions:
        d_upper = spring.upper_at - bodies[spring.upper].offset
        d_lower = spring.lower_at - bodies[spring.lower].offset
        per_direction = {"x": (spring.stiffness_x, spring.damping_x), "y": (spring.stiffness_y, spring.damping_y), "z": (spring.stiffness, spring.damping)}
        for direction, (stiffness, damping) in per_direction.items():
            if stiffness == 0.0 and damping == 0.0:
                continue
            for e in (-spring.semi_spacing, spring.semi_spacing):
                if direction == "y":
                    strains.append(-0.5 * (d_upper**2 - d_lower**2))
                elif direction == "x":
                    strains.append(-e * (d_upper - d_lower))
                else:
                    strains.append(0.0)
        if spring.roll_stiffness != 0.0:
            strains.append(0.0)
    return np.array(strains)


def curve_force(matrices: "VehicleMatrices", bodies, suspensions) -> np.ndarray:
    """Generalised force of the suspensions on the undisplaced bodies per unit curvature
    [N m, N m^2]: -B^T diag(k) (elongation per curvature), so that on a curve of curvature kappa
    the springs act with -K u + kappa x this (constant: the frames move along a constant curve)."""
    return -matrices.B.T @ (matrices.k * curve_strains(bodies, suspensions))


def assemble(bodies, suspensions) -> VehicleMatrices:
    """The linear 3D vehicle of these bodies and suspensions (see VehicleMatrices)."""
    import scipy.sparse as sparse
    dofs = dof_map(bodies)
    B, k, c, labels = spring_elements(bodies, suspensions, dofs)
    rows = sparse.csr_matrix(B)  # a spring touches at most a dozen DOFs
    K = (rows.T @ sparse.diags(k) @ rows).toarray()
    C = (rows.T @ sparse.diags(c) @ rows).toarray()
    return VehicleMatrices(mass_vector(bodies, dofs), K, C, dofs, B, k, c, labels)


def gravity_3d(bodies, dofs: DofMap, g: float) -> np.ndarray:
    """Weight on every bounce DOF [N] (downwards positive; centres of gravity carry no moment)."""
    f = np.zeros(dofs.size)
    for i, body in enumerate(bodies):
        f[dofs.z[i]] = body.mass * g
    return f


def wheel_loads_per_rail(matrices: VehicleMatrices, bodies, wheels, force: np.ndarray, b0: float = CONTACT_SEMI_SPACING) -> np.ndarray:
    """Static wheel loads (Q_left, Q_right) per wheelset [N] under the generalised `force` [N, N m]
    (gravity, and any steady load such as a lateral one), every wheelset held on rigid rails.

    The rails hold each wheelset's DOFs and push on its wheels at the contact points, r0 (the
    wheelset's centre height) below its centre and at e = -b0 (left) and +b0 (right): vertical Q
    (upwards) and lateral Y. Their generalised forces are -(Q_l + Q_r) on bounce, Y_l + Y_r on
    sway and b0 (Q_l - Q_r) - r0 (Y_l + Y_r) on roll, so Q_l - Q_r follows from the roll and sway
    reactions together. A wheelset without roll freedom shares its load equally.
    """
    d = matrices.dofs
    held = np.unique(np.concatenate([[j for j in d.of(w).values()] for w in wheels]).astype(np.int64))
    free = np.setdiff1d(np.arange(d.size), held)
    u = np.zeros(d.size)
    u[free] = np.linalg.solve(matrices.K[np.ix_(free, free)], force[free])
    support = matrices.K @ u - force
    loads = np.zeros((len(wheels), 2))
    for n, w in enumerate(wheels):
        total = -support[d.z[w]]
        moment = 0.0
        if d.roll[w] >= 0:
            lateral = support[d.y[w]] if d.y[w] >= 0 else 0.0
            moment = (support[d.roll[w]] + bodies[w].cg_height * lateral) / b0
        loads[n] = 0.5 * (total + moment), 0.5 * (total - moment)
    return loads


def wheelset_dof_table(dofs: DofMap, wheels) -> np.ndarray:
    """(n_wheelsets, 4) DOFs of each wheelset's y, z, roll, yaw (-1 where absent), front to back."""
    w = dofs.wheel_dofs(wheels)
    return np.column_stack([w["y"], w["z"], w["roll"], w["yaw"]]).astype(np.int64)


def carbody_channels(bodies, dofs: DofMap, pivots, direction: str) -> tuple:
    """Per pivot (carbody, offset), the (DOF, coefficient) pairs of its acceleration in
    `direction` ("z" or "y") on the carbody's centre line at its centre-of-gravity height (the
    floor height is not in the data)."""
    channels = []
    for body, at in pivots:
        row = point_row(bodies, dofs, body, at, 0.0, bodies[body].cg_height, direction)
        channels.append(tuple((int(j), float(row[j])) for j in np.flatnonzero(row)))
    return tuple(channels)


def crossing_inputs(vehicle) -> dict:
    """The fields of the 3D integrator's linear train (eurocheck.ttbi.crossing3d.Vehicle3D) for
    a VehicleTrain: M, K, C (sparse), gravity, the wheelset offsets and DOF table, b0, and r0 as
    each wheelset's centre height (NOMINAL_WHEEL_RADIUS where none is given); carbody channels
    vertical and (where it sways) lateral; each body's sway and bounce DOF and the suspensions'
    force per unit curvature (`curve_force`), for a curved track."""
    import scipy.sparse as sparse
    m = assemble(vehicle.bodies, vehicle.suspensions)
    lateral = carbody_channels(vehicle.bodies, m.dofs, vehicle.pivots, "y") if m.dofs.lateral.size else ()
    r0 = np.array([vehicle.bodies[w].cg_height or NOMINAL_WHEEL_RADIUS for w in vehicle.wheels])
    return dict(
        mass=m.mass, stiffness=sparse.csr_matrix(m.K), damping=sparse.csr_matrix(m.C), gravity=gravity_3d(vehicle.bodies, m.dofs, G),
        wheelset_offsets=vehicle.wheel_offsets.astype(float), wheelset_dofs=wheelset_dof_table(m.dofs, vehicle.wheels),
        b0=np.full(len(vehicle.wheels), CONTACT_SEMI_SPACING), r0=r0,
        vertical_channels=carbody_channels(vehicle.bodies, m.dofs, vehicle.pivots, "z"), lateral_channels=lateral,
        body_dofs=np.column_stack([m.dofs.y, m.dofs.z]).astype(np.int64), curve_force=curve_force(m, vehicle.bodies, vehicle.suspensions),
    )  # fmt: skip
