"""Euler-Bernoulli beam finite elements over any number of spans: modes and static deflections.

Cubic Hermite elements (deflection and rotation at each node), consistent mass, vertical supports
at nodes. Sections may change from element to element.

Besides vertical bending (field "w", always present) a mesh may carry lateral bending ("v", EI
about the vertical axis) and uniform torsion ("phi", St Venant GJ with the polar mass moment of
inertia about the shear centre), each on the same cubic Hermite shape functions. Torsion is a
second-order field: its slope phi' may jump where GJ changes and at the supports (the torque jumps
by the support's reaction), so the slope DOF is doubled there. Supports are fork supports: w, v and
phi vanish. A deck mass centre off the shear centre couples the fields through the mass matrix:
the mass centre moves by w + e_y phi (down) and v + e_z phi (lateral), phi positive turning the
+y side down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
# scipy.linalg is imported in the functions that use it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call them.


@dataclass(frozen=True)
class BeamMesh:
    """Nodes along the deck [m], element properties, supported node indices."""

    x: np.ndarray  # (n_nodes,)
    bending_stiffness: np.ndarray  # (n_elements,) [N m2]
    mass_per_length: np.ndarray  # (n_elements,) [kg/m]
    supports: np.ndarray  # node indices with w = 0 (and v = phi = 0 where those fields exist)
    hinges: tuple[int, ...] = ()  # node indices where the rotation may jump (simply supported spans)
    lateral_bending_stiffness: np.ndarray | None = None  # (n_elements,) [N m2]; None: no field "v"
    torsional_stiffness: np.ndarray | None = None  # (n_elements,) GJ [N m2]; None: no field "phi"
    torsional_mass_inertia: np.ndarray | None = None  # (n_elements,) about the shear centre [kg m2/m]
    mass_centre_offset: float = 0.0  # e_y [m]
    mass_centre_height: float = 0.0  # e_z [m]

    @property
    def length(self) -> float:
        return float(self.x[-1] - self.x[0])

    @property
    def fields(self) -> tuple[str, ...]:
        present = ["w"]
        if self.lateral_bending_stiffness is not None:
            present.append("v")
        if self.torsional_stiffness is not None:
            present.append("phi")
        return tuple(present)

    def _releases(self, field: str) -> tuple[int, ...]:
        """Nodes where the slope DOF of `field` is doubled."""
        if field != "phi":
            return self.hinges
        inner_supports = {int(n) for n in self.supports if 0 < n < self.x.size - 1}
        GJ = self.torsional_stiffness
        changes = {int(k) + 1 for k in np.flatnonzero(GJ[1:] != GJ[:-1])}
        return tuple(sorted(inner_supports | changes))

    def _field_sizes(self) -> dict[str, int]:
        return {f: 2 * self.x.size + len(self._releases(f)) for f in self.fields}

    def field_offset(self, field: str) -> int:
        offset = 0
        for f, size in self._field_sizes().items():
            if f == field:
                return offset
            offset += size
        raise KeyError(f"the mesh has no field {field!r}")

    @property
    def n_dofs(self) -> int:
        return sum(self._field_sizes().values())

    def element_dofs(self, field: str = "w") -> np.ndarray:
        """(n_elements, 4) global DOFs (value, slope at the start; value, slope at the end) of each
        element in `field`; an element starting at a release node uses that node's second slope
        DOF, numbered after the field's nodal DOFs."""
        e = np.arange(self.x.size - 1)
        dofs = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
        for i, node in enumerate(self._releases(field)):
            dofs[node, 1] = 2 * self.x.size + i
        return dofs + self.field_offset(field)

    def value_dofs(self, field: str) -> np.ndarray:
        """Global DOF of the value of `field` at every node."""
        return self.field_offset(field) + 2 * np.arange(self.x.size)


def mesh_spans(spans: list[float], bending_stiffness: list[float], mass_per_length: list[float], elements_per_span: int = 24) -> BeamMesh:
    """A continuous beam over `spans` [m], supported at both ends and between spans; one section per span."""
    if not (len(spans) == len(bending_stiffness) == len(mass_per_length)) or not spans:
        raise ValueError("one bending stiffness and one mass per length per span")
    nodes = [0.0]
    EI, m, supports = [], [], [0]
    for L, k, mu in zip(spans, bending_stiffness, mass_per_length):
        start = nodes[-1]
        nodes.extend(start + L * np.arange(1, elements_per_span + 1) / elements_per_span)
        EI.extend([k] * elements_per_span)
        m.extend([mu] * elements_per_span)
        supports.append(len(nodes) - 1)
    return BeamMesh(np.array(nodes), np.array(EI), np.array(m), np.array(supports))


def element_matrices(EI: float, m: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a cubic Hermite beam element, DOFs (w1, t1, w2, t2).

    Przemieniecki, Theory of Matrix Structural Analysis (1968), eqs. 5.116 and 11.41.

    Args:
        EI (float): bending stiffness [N m2]. m (float): mass per length [kg/m].
        h (float): element length [m].
    """
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2], [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])
    mm = m * h / 420 * np.array(
        [[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2], [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]]
    )
    return k, mm


def torsion_element_stiffness(GJ: float, h: float) -> np.ndarray:
    """Stiffness of St Venant torsion on cubic Hermite shape functions, DOFs (phi1, phi1', phi2, phi2').

    GJ times the integral of N'^T N' over the element (the matrix of Przemieniecki (1968) eq. 15.9,
    there the geometric stiffness of an axial force).

    Args:
        GJ (float): torsional stiffness [N m2]. h (float): element length [m].
    """
    return GJ / (30 * h) * np.array([[36, 3 * h, -36, 3 * h], [3 * h, 4 * h**2, -3 * h, -(h**2)], [-36, -3 * h, 36, -3 * h], [3 * h, -(h**2), -3 * h, 4 * h**2]])


def _element_blocks(mesh: BeamMesh, e: int, h: float):
    """(dofs_a, dofs_b, K block, M block) of element e for every field and every mass coupling."""
    k_w, shape_mass = element_matrices(mesh.bending_stiffness[e], 1.0, h)
    m = mesh.mass_per_length[e]
    dof = {f: mesh.element_dofs(f)[e] for f in mesh.fields}
    zero = np.zeros((4, 4))
    blocks = [(dof["w"], dof["w"], k_w, m * shape_mass)]
    if "v" in dof:
        blocks.append((dof["v"], dof["v"], element_matrices(mesh.lateral_bending_stiffness[e], 1.0, h)[0], m * shape_mass))
    if "phi" in dof:
        blocks.append((dof["phi"], dof["phi"], torsion_element_stiffness(mesh.torsional_stiffness[e], h), mesh.torsional_mass_inertia[e] * shape_mass))
        couplings = [("w", mesh.mass_centre_offset), ("v", mesh.mass_centre_height)]
        for field, eccentricity in couplings:
            if field in dof and eccentricity != 0.0:
                blocks.append((dof[field], dof["phi"], zero, m * eccentricity * shape_mass))
                blocks.append((dof["phi"], dof[field], zero, m * eccentricity * shape_mass))
    return blocks


def assemble(mesh: BeamMesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Global K and M on the free DOFs, and the indices of those DOFs in the full vector."""
    if "phi" not in mesh.fields and mesh.mass_centre_offset != 0.0:
        raise ValueError("a mass centre off the shear centre needs the torsion field")
    n = mesh.n_dofs
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e, h in enumerate(np.diff(mesh.x)):
        for rows, cols, k, mm in _element_blocks(mesh, e, h):
            K[np.ix_(rows, cols)] += k
            M[np.ix_(rows, cols)] += mm
    fixed = np.concatenate([mesh.value_dofs(f)[mesh.supports] for f in mesh.fields])
    free = np.setdiff1d(np.arange(n), fixed)
    return K[np.ix_(free, free)], M[np.ix_(free, free)], free


def _hermite(mesh: BeamMesh, x: np.ndarray, derivative: int = 0, side: str = "right") -> tuple[np.ndarray, np.ndarray]:
    """Element index and the 4 Hermite weights (or their x-derivatives) at positions x; at a
    node, the element on `side` of it."""
    x = np.clip(np.asarray(x, dtype=float), mesh.x[0], mesh.x[-1])
    if side == "right":
        e = np.clip(np.searchsorted(mesh.x, x, side="right") - 1, 0, mesh.x.size - 2)
    else:
        e = np.clip(np.searchsorted(mesh.x, x, side="left") - 1, 0, mesh.x.size - 2)
    h = mesh.x[e + 1] - mesh.x[e]
    s = (x - mesh.x[e]) / h
    if derivative == 0:
        w = np.stack([1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, h * (-(s**2) + s**3)], axis=1)
    else:
        w = np.stack([(-6 * s + 6 * s**2) / h, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / h, -2 * s + 3 * s**2], axis=1)
    return e, w


def interpolate(mesh: BeamMesh, vectors: np.ndarray, x: np.ndarray, derivative: int = 0, side: str = "right", field: str = "w") -> np.ndarray:
    """Values of `field` at x for full DOF vectors (n_vectors, n_dofs): (len(x), n_vectors)."""
    e, w = _hermite(mesh, x, derivative, side)
    dofs = mesh.element_dofs(field)[e]  # (n_x, 4)
    return np.einsum("xk,vxk->xv", w, vectors[:, dofs])


@dataclass(frozen=True)
class FEModes:
    """Mass-normalised modes of a beam mesh."""

    mesh: BeamMesh
    frequencies: np.ndarray  # [Hz]
    vectors: np.ndarray  # (n_modes, n_dofs), zero at the supports
    kinetic_shares: dict[str, np.ndarray] | None = None  # per field, share of each mode's modal mass [-]

    def dominant_fields(self) -> np.ndarray:
        """The field ('w', 'v' or 'phi') holding most of each mode's modal mass."""
        if self.kinetic_shares is None:
            return np.full(self.frequencies.size, "w")
        names = list(self.kinetic_shares)
        shares = np.stack([self.kinetic_shares[f] for f in names])
        return np.array(names)[np.argmax(shares, axis=0)]

    def shapes(self, x: np.ndarray) -> np.ndarray:
        """Mode shapes at x, (len(x), n_modes) [1/sqrt(kg)]; zero off the deck."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        on = (x >= self.mesh.x[0]) & (x <= self.mesh.x[-1])
        return np.where(on[:, None], interpolate(self.mesh, self.vectors, x), 0.0)


def _field_masses(mesh: BeamMesh, full: np.ndarray) -> dict[str, np.ndarray]:
    """Each mode's modal mass held by each field alone (no coupling terms) [-]."""
    shares = {}
    for field in mesh.fields:
        own = BeamMesh(mesh.x, mesh.bending_stiffness, mesh.mass_per_length, mesh.supports, mesh.hinges, mesh.lateral_bending_stiffness, mesh.torsional_stiffness, mesh.torsional_mass_inertia)
        M = np.zeros((mesh.n_dofs, mesh.n_dofs))
        for e, h in enumerate(np.diff(mesh.x)):
            for rows, cols, _, mm in _element_blocks(own, e, h):
                if rows[0] == cols[0] and rows[0] in own.element_dofs(field)[e]:
                    M[np.ix_(rows, cols)] += mm
        shares[field] = np.einsum("mi,ij,mj->m", full, M, full)
    return shares


def modes(mesh: BeamMesh, n_modes: int) -> FEModes:
    """The n_modes lowest modes, normalised to unit modal mass."""
    import scipy.linalg
    K, M, free = assemble(mesh)
    n_modes = min(n_modes, free.size)
    values, vectors = scipy.linalg.eigh(K, M, subset_by_index=[0, n_modes - 1])
    full = np.zeros((n_modes, mesh.n_dofs))
    full[:, free] = vectors.T
    shares = _field_masses(mesh, full) if len(mesh.fields) > 1 else None
    # sign convention: the largest nodal value of each mode's dominant field positive
    values_at_nodes = np.stack([full[:, mesh.value_dofs(f)] for f in mesh.fields], axis=1)  # (modes, fields, nodes)
    dominant = np.argmax(np.stack([shares[f] for f in mesh.fields], axis=1), axis=1) if shares else np.zeros(n_modes, dtype=int)
    own = values_at_nodes[np.arange(n_modes), dominant]
    signs = np.sign(own[np.arange(n_modes), np.argmax(np.abs(own), axis=1)])
    return FEModes(mesh, np.sqrt(np.maximum(values, 0.0)) / (2 * np.pi), full * signs[:, None], shares)


def unit_load_vector(mesh: BeamMesh, a: float) -> np.ndarray:
    """Consistent nodal load vector (full DOFs) of a unit downward force at a."""
    e, w = _hermite(mesh, np.array([a]))
    f = np.zeros(mesh.n_dofs)
    f[mesh.element_dofs()[e[0]]] = w[0]
    return f


def deflection_influence(mesh: BeamMesh, points: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Deflection at each point due to a unit force at each a, (len(points), len(a)) [m/N].

    By Maxwell's reciprocity it is the deflection at a under a unit force at the point: one
    static solve per point.
    """
    import scipy.linalg
    K, _, free = assemble(mesh)
    loads = np.array([unit_load_vector(mesh, p)[free] for p in np.atleast_1d(points)])
    solution = np.zeros((loads.shape[0], mesh.n_dofs))
    solution[:, free] = scipy.linalg.solve(K, loads.T, assume_a="sym").T
    return interpolate(mesh, solution, np.atleast_1d(a)).T


def end_rotation_influence(mesh: BeamMesh, a: np.ndarray) -> np.ndarray:
    """Rotation of the deck ends (first and last node) due to a unit downward force at each a,
    (2, len(a)) [rad/N], positive for the rotation a downward load in the end span causes.

    By reciprocity it is the deflection at a under a unit moment at the end: one solve per end.
    """
    import scipy.linalg
    K, _, free = assemble(mesh)
    n_last = mesh.x.size - 1
    end_dofs = [1, mesh.element_dofs()[n_last - 1, 3]]
    loads = np.zeros((2, mesh.n_dofs))
    loads[0, end_dofs[0]] = 1.0
    loads[1, end_dofs[1]] = 1.0
    solution = np.zeros((2, mesh.n_dofs))
    solution[:, free] = scipy.linalg.solve(K, loads[:, free].T, assume_a="sym").T
    values = interpolate(mesh, solution, np.atleast_1d(a)).T
    # w positive downwards, rotation dw/dx: the left end turns with dw/dx > 0, the right with dw/dx < 0
    return np.stack([values[0], -values[1]])
