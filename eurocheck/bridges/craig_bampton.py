"""A reduced bridge model exported by an FE program as a Craig-Bampton basis, read into modes.

The FE program writes the reduced mass and stiffness matrices of its basis (fixed-interface
eigenmodes and static constraint modes, u = H q; seed 001 uses 168 eigenmodes and 24 static
modes) and the shapes of every basis vector at the two rails along the track. eurocheck
diagonalises the reduced pair (scipy.linalg.eigh), so that the integrator sees ordinary
mass-normalised modes of the bridge with their shapes at the rails.

File format (.npz, numpy.savez; no pickled objects), arrays:

    mass, stiffness       (n, n)       reduced matrices, symmetric, positive definite
    x                     (n_x,)       positions along the track from the deck start, ascending
    w_left, w_right       (n, n_x)     vertical shape of each basis vector at the rails (down +)
    v_left, v_right       (n, n_x)     lateral shape at the rails (towards the left rail +)
    w, v                  (n, n_x)     optional: vertical on the track axis, lateral of the deck
                                       centre line (else the mean of the two rails)
    mass_unit, length_unit  ()         strings: the FE program's consistent units ("kg" and "m",
                                       "t" and "mm", ...), time in seconds
    n_static              ()           optional: how many of the n vectors are static modes

In a consistent unit system the energies q^T M q / s^2 and q^T K q are in mass_unit
length_unit^2 / s^2 whatever each coordinate q is (a modal amplitude, a translation, a
rotation), so reading scales both matrices by that factor and the shapes and x by the length
factor; the frequencies do not change.
"""

from __future__ import annotations

from dataclasses import dataclass
import zipfile
from pathlib import Path
from typing import NamedTuple

import numpy as np
# scipy.linalg is imported in the functions that use it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call them.

from eurocheck.bridges import fe_beam
from eurocheck.bridges.modal import ModalBridge, spline_pieces
from eurocheck.bridges.modal_file import FREQUENCY_RANGE, _coverage_problem, _raiser
from eurocheck.bridges.torsion import RAIL_HEIGHT_ABOVE_SHEAR_CENTRE, TWIST_GAUGE
from eurocheck.units import LENGTH, MASS, Kind, QuantityError, quantity_from_text

#: largest asymmetry accepted, |A - A^T| / max |A| [-]: exports round to some 1e-12 .. 1e-9
SYMMETRY_TOLERANCE = 1e-8
#: largest reduced model read [basis vectors]
MAX_BASIS = 5000
RAIL_SHAPES = ("w_left", "w_right", "v_left", "v_right")
OPTIONAL_SHAPES = ("w", "v")


class ReducedModel(NamedTuple):
    """A Craig-Bampton reduction: u = basis q on the full (free) DOFs."""

    mass: np.ndarray  # (n, n)
    stiffness: np.ndarray  # (n, n)
    basis: np.ndarray  # (n_full, n): eigenmodes first, then the constraint modes
    n_eigen: int
    n_static: int


def craig_bampton_reduction(K: np.ndarray, M: np.ndarray, boundary: np.ndarray, n_modes: int) -> ReducedModel:
    """Fixed-interface modes and static constraint modes of (K, M) for the `boundary` DOFs.

    Craig & Bampton (1968), AIAA J. 6(7), 1313-1319, eqs. 6-12.
    H = [[Phi_ik, -K_ii^-1 K_ib], [0, I]]; reduced matrices H^T M H, H^T K H.

    Args:
        K, M (ndarray): stiffness and mass on the free DOFs [SI]. boundary (ndarray): indices of
            the interface DOFs kept as physical coordinates [-]. n_modes (int): fixed-interface
            modes kept, k [-].
    """
    import scipy.linalg
    n = K.shape[0]
    boundary = np.asarray(boundary, dtype=int)
    interior = np.setdiff1d(np.arange(n), boundary)
    K_ii, M_ii = K[np.ix_(interior, interior)], M[np.ix_(interior, interior)]
    _, Phi = scipy.linalg.eigh(K_ii, M_ii, subset_by_index=[0, n_modes - 1])
    Psi = -scipy.linalg.solve(K_ii, K[np.ix_(interior, boundary)], assume_a="sym")
    H = np.zeros((n, n_modes + boundary.size))
    H[np.ix_(interior, np.arange(n_modes))] = Phi
    H[np.ix_(interior, n_modes + np.arange(boundary.size))] = Psi
    H[boundary, n_modes + np.arange(boundary.size)] = 1.0
    symmetric = lambda A: 0.5 * (A + A.T)  # noqa: E731
    return ReducedModel(symmetric(H.T @ M @ H), symmetric(H.T @ K @ H), H, n_modes, int(boundary.size))


def write_reduced_model(path: Path, model: ReducedModel, x: np.ndarray, shapes: dict[str, np.ndarray], mass_unit: str = "kg", length_unit: str = "m") -> None:
    """Write `model` and the shapes of its basis (each (n, n_x)) in the format read_reduced_model reads."""
    arrays = {"mass": model.mass, "stiffness": model.stiffness, "x": np.asarray(x, dtype=float), **shapes}
    np.savez(path, **arrays, mass_unit=np.array(mass_unit), length_unit=np.array(length_unit), n_static=np.array(model.n_static))


@dataclass(frozen=True)
class ReducedData:
    """A reduced model as read, in SI: matrices [kg and N/m per coordinate unit squared],
    positions [m], basis shapes [m per coordinate unit]."""

    path: Path
    mass: np.ndarray
    stiffness: np.ndarray
    x: np.ndarray
    shapes: dict[str, np.ndarray]  # w_left, w_right, v_left, v_right, w, v: (n, n_x)
    n_static: int | None


def read_reduced_model(path: Path, key: str, deck_length: float) -> ReducedData:
    """The reduced model of a .npz file, checked (InputError naming the file, the array, what
    was expected and what was found), converted to SI."""
    fail = _raiser(str(path), key)
    arrays = _load_arrays(path, fail)
    mass, stiffness = _matrix(arrays, "mass", fail), _matrix(arrays, "stiffness", fail)
    if stiffness.shape != mass.shape:
        fail("'stiffness' of the size of 'mass' (one row and column per basis vector)", f"'mass' {_size(mass)}, 'stiffness' {_size(stiffness)}")
    x = _positions(arrays, fail)
    shapes = {name: _shape_array(arrays, name, mass.shape[0], x.size, fail) for name in RAIL_SHAPES + OPTIONAL_SHAPES if name in arrays or name in RAIL_SHAPES}
    energy, length = _unit_factor(arrays, "mass_unit", MASS, fail), _unit_factor(arrays, "length_unit", LENGTH, fail)
    energy *= length**2
    coverage = _coverage_problem(x * length, deck_length)
    if coverage is not None:
        fail(*coverage)
    n_static = int(_numbers(arrays, "n_static", fail)) if "n_static" in arrays else None
    return ReducedData(path, mass * energy, stiffness * energy, x * length, {k: v * length for k, v in shapes.items()}, n_static)


def _load_arrays(path: Path, fail) -> dict[str, np.ndarray]:
    expected = "a .npz file of numpy arrays (numpy.savez), without pickled objects"
    if not path.is_file():
        fail(expected, "no such file")
    try:
        with np.load(path, allow_pickle=False) as npz:
            if not isinstance(npz, np.lib.npyio.NpzFile):
                fail(expected, "a single array (.npy), not an archive of named arrays")
            return {name: npz[name] for name in npz.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        fail(expected, f"a file numpy cannot read as one ({type(exc).__name__})")


def _size(a: np.ndarray) -> str:
    return " x ".join(str(n) for n in a.shape) if a.ndim else "a single value"


def _numbers(arrays: dict, name: str, fail) -> np.ndarray:
    if name not in arrays:
        fail(f"an array '{name}'", f"arrays {', '.join(sorted(arrays)) or '(none)'}")
    a = arrays[name]
    if a.dtype.kind not in "fiu":
        fail(f"numbers in '{name}'", f"an array of {a.dtype}")
    a = a.astype(float)
    if not np.all(np.isfinite(a)):
        fail(f"finite numbers in '{name}'", f"{int(np.sum(~np.isfinite(a)))} values nan or infinite")
    return a


def _matrix(arrays: dict, name: str, fail) -> np.ndarray:
    """A square, symmetric, positive definite matrix."""
    import scipy.linalg
    A = _numbers(arrays, name, fail)
    if A.ndim != 2 or A.shape[0] != A.shape[1] or not 1 <= A.shape[0] <= MAX_BASIS:
        fail(f"a square '{name}' matrix, 1 to {MAX_BASIS} basis vectors", _size(A))
    asymmetry = np.abs(A - A.T)
    scale = max(np.abs(A).max(), 1e-300)
    if asymmetry.max() > SYMMETRY_TOLERANCE * scale:
        i, j = np.unravel_index(np.argmax(asymmetry), A.shape)
        fail(f"a symmetric '{name}' matrix (|A_ij - A_ji| within {SYMMETRY_TOLERANCE:g} of its largest entry)", f"A[{i}, {j}] = {A[i, j]:.6g}, A[{j}, {i}] = {A[j, i]:.6g}")
    lowest = scipy.linalg.eigvalsh(A, subset_by_index=[0, 0])[0]
    if lowest <= 1e-12 * scale:
        singular = name == "stiffness" and lowest > -1e-9 * scale
        hint = " (a rigid-body motion: the supports must be held in the reduced model)" if singular else ""
        fail(f"a positive definite '{name}' matrix", f"its lowest eigenvalue {lowest:.4g}, against a largest entry {scale:.4g}{hint}")
    return 0.5 * (A + A.T)


def _positions(arrays: dict, fail) -> np.ndarray:
    x = _numbers(arrays, "x", fail)
    if x.ndim != 1 or x.size < 3:
        fail("'x' a list of at least 3 positions", _size(x))
    if np.any(np.diff(x) <= 0):
        k = int(np.argmax(np.diff(x) <= 0)) + 1
        fail("positions 'x' ascending", f"x[{k}] = {x[k]:g} after x[{k - 1}] = {x[k - 1]:g}")
    return x


def _shape_array(arrays: dict, name: str, n: int, n_x: int, fail) -> np.ndarray:
    a = _numbers(arrays, name, fail)
    if a.shape != (n, n_x):
        fail(f"'{name}' {n} x {n_x} (a row per basis vector of 'mass', a column per position of 'x')", _size(a))
    return a


def _unit_factor(arrays: dict, name: str, kind: Kind, fail) -> float:
    """The SI value of one `name` unit (a mass or a length)."""
    expected = f"'{name}' the name of {kind.name} unit, such as '{kind.si_unit}'"
    if name not in arrays or arrays[name].dtype.kind != "U" or arrays[name].ndim != 0:
        fail(expected, f"arrays {', '.join(sorted(arrays))}" if name not in arrays else f"an array of {arrays[name].dtype}, {_size(arrays[name])}")
    text = str(arrays[name])
    try:
        quantity = quantity_from_text("1 " + text)
    except QuantityError as exc:
        fail(expected, str(exc))
    if quantity.dimensionality != kind.dimensionality:
        fail(expected, f"'{text[:40]}', not {kind.name}")
    return float(quantity.to(kind.si_unit).magnitude)


def reduced_modal_bridge(data: ReducedData, spans: tuple[float, ...], damping_ratio: float, n_modes: int | None = None, frequency_limit: float | None = None, key: str = "bridge.reduced_model") -> ModalBridge:
    """The modes of the reduced model (scipy.linalg.eigh of stiffness and mass, M-orthonormal),
    the first `n_modes` or those up to `frequency_limit` [Hz], as a ModalBridge with vertical and
    lateral shapes at both rails; static flexibility from every mode of the reduced model."""
    import scipy.linalg
    values, Q = scipy.linalg.eigh(data.stiffness, data.mass)
    frequencies = np.sqrt(np.maximum(values, 0.0)) / (2 * np.pi)
    low = FREQUENCY_RANGE[0]  # no upper bound: the static modes' own frequencies may lie high
    if frequencies[0] < low:
        _raiser(str(data.path), key)(f"natural frequencies of the reduced model from {low:g} Hz", f"{frequencies[0]:.4g} Hz for its lowest mode")
    keep = n_modes if n_modes is not None else int(np.sum(frequencies <= frequency_limit))
    keep = max(1, min(keep, frequencies.size))
    modal = {name: Q.T @ basis for name, basis in data.shapes.items()}  # (n_modes, n_x) [1/sqrt(kg)]
    pieces = lambda name: spline_pieces(data.x, modal[name][:keep])  # noqa: E731
    track = modal["w"] if "w" in modal else 0.5 * (modal["w_left"] + modal["w_right"])
    deck = modal["v"] if "v" in modal else 0.5 * (modal["v_left"] + modal["v_right"])
    shapes = spline_pieces(data.x, track[:keep])
    every = spline_pieces(data.x, track)
    omega2 = (2 * np.pi * frequencies) ** 2

    def flexibility(points, a):
        return (every.values(np.atleast_1d(points)) / omega2) @ every.values(np.atleast_1d(a)).T

    def end_rotation(a):
        slopes = every.values(data.x[[0, -1]], derivative=1) / omega2  # (2, n_modes)
        values = slopes @ every.values(np.atleast_1d(a)).T
        return np.stack([values[0], -values[1]])

    statics = f", {data.n_static} of them static modes" if data.n_static is not None else ""
    return ModalBridge(
        kind="modal",
        deck_length=float(sum(spans)),
        spans=tuple(spans),
        supports=np.concatenate([[0.0], np.cumsum(spans)]),
        frequencies=frequencies[:keep],
        damping_ratios=np.full(keep, damping_ratio),
        shapes=shapes,
        rails=(pieces("w_left"), pieces("w_right")),
        next_frequency=float(frequencies[keep]) if frequencies.size > keep else None,
        description=f"{keep} of {frequencies.size} modes of the Craig-Bampton model {data.path.name} ({frequencies.size} basis vectors{statics}), cubic spline through {data.x.size} positions",
        static_flexibility=flexibility,
        end_rotation=end_rotation,
        lateral_rails=(pieces("v_left"), pieces("v_right")),
        lateral_deck=spline_pieces(data.x, deck[:keep]),
    )


def beam_interface_dofs(mesh: fe_beam.BeamMesh, nodes: np.ndarray) -> np.ndarray:
    """Indices, among the free DOFs of fe_beam.assemble, of the value and slope of every field at
    `nodes` (nodes without a doubled slope DOF)."""
    _, _, free = fe_beam.assemble(mesh)
    wanted = np.concatenate([np.concatenate([mesh.value_dofs(f)[nodes], mesh.value_dofs(f)[nodes] + 1]) for f in mesh.fields])
    return np.flatnonzero(np.isin(free, wanted))


def beam_rail_shapes(mesh: fe_beam.BeamMesh, vectors: np.ndarray, x: np.ndarray, track: float = 0.0, rail_height: float = RAIL_HEIGHT_ABOVE_SHEAR_CENTRE) -> dict[str, np.ndarray]:
    """Shapes at the rails of full DOF vectors (n, n_dofs) of a beam mesh, each (n, len(x)):
    vertical w + y phi at y = track +- gauge / 2, lateral v + h_r phi, as a program exporting
    the basis would sample them."""
    field = lambda name: fe_beam.interpolate(mesh, vectors, x, field=name).T if name in mesh.fields else np.zeros((vectors.shape[0], np.size(x)))  # noqa: E731
    w, v, phi = field("w"), field("v"), field("phi")
    left, right = track + TWIST_GAUGE / 2, track - TWIST_GAUGE / 2
    lateral = v + rail_height * phi
    return {"w_left": w + left * phi, "w_right": w + right * phi, "v_left": lateral, "v_right": lateral, "w": w + track * phi, "v": v}
