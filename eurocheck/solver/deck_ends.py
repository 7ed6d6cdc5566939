"""Displacements of the deck ends under vertical traffic (EN 1991-2 6.5.4.5.2).

A deck end turns by theta under alpha x LM71 (and alpha x SW/0 on continuous decks), no dynamic
factor. The top of the deck, h above the neutral axis, then moves along the track by
delta_H = theta h, and the part of the deck beyond the bearing, c long, lifts by delta_V = theta c
(rigid bearings; the deflection of that overhang under a load standing on it is not included).

Every deck end is checked: both ends of a single span or of a continuous girder, and every span
end of a series of simply supported spans. Between two adjacent decks the limits concern the
relative displacement (the code's "relative to the adjacent construction"), read here as:
delta_H = h (theta_1 + theta_2), both tops moving away from the joint; delta_V = c |theta_1 -
theta_2|, both overhangs lifting. At an abutment the adjacent construction does not move.

The load models are placed at their worst on the influence line of that combination, so that an
axle group straddling a joint is found where it governs.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
# scipy.linalg is imported in the functions that use it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call them.

from eurocheck.bridges import fe_beam
from eurocheck.bridges.continuous import Section, mesh
from eurocheck.solver.static_loads import lm71_extreme, load_grid, sw_extreme

if TYPE_CHECKING:
    from eurocheck.bridges.model import BridgeModel
    from eurocheck.config.loader import Case

#: Load models of the deck-end displacements (EN 1991-2 6.5.4.5.2: LM71 and, where required,
#: SW/0; alpha x, no Phi). SW/0 is required on continuous decks (EN 1991-2 6.3.3(2)).
LOAD_MODELS_SIMPLE = ("LM71",)
LOAD_MODELS_CONTINUOUS = ("LM71", "SW/0")
#: Sides of a support: the span ending there (left) and the span starting there (right).
LEFT, RIGHT = 0, 1


@dataclass(frozen=True)
class DeckEnd:
    """A deck end: at an abutment (one side of the first or last support) or a joint between two
    adjacent decks (both sides of an intermediate support)."""

    label: str
    support: int  # index into the supports of the rotation array
    x: float  # position along the deck [m]
    sides: tuple[int, ...]  # (RIGHT,) deck start, (LEFT,) deck end, (LEFT, RIGHT) joint


@dataclass(frozen=True)
class EndDisplacement:
    """Largest displacement at one deck end [m] (alpha included) and the load that gives it."""

    end: DeckEnd
    value: float
    model: str  # "LM71" or "SW/0"
    alpha: float
    position: float  # LM71 axle-group centre or SW first patch start [m]
    rotation: float  # the end rotation behind it (abutment) or the sum / difference (joint) [rad]


@dataclass(frozen=True)
class DeckEndResponse:
    """delta_H and delta_V at every deck end; empty with the reason where an input is missing."""

    horizontal: tuple[EndDisplacement, ...] = ()
    vertical: tuple[EndDisplacement, ...] = ()
    horizontal_reason: str = ""
    vertical_reason: str = ""
    rotations_from_modes: bool = False  # imported modes: rotations from the retained modes only


def support_rotation_influence(mesh: fe_beam.BeamMesh, a: np.ndarray) -> np.ndarray:
    """Rotation on each side of every support under a unit force at each a, (n_supports, 2, n_a)
    [rad/N]; positive as a load in that span turns it (LEFT: the end of the span before the
    support, -dw/dx; RIGHT: the start of the span after it, +dw/dx); zero off the deck's ends.

    By reciprocity each is the deflection at a under a unit moment on that rotation DOF: one
    solve per rotation. The deflection under nodal moments is cubic between nodes, so the Hermite
    elements give it exactly.
    """
    import scipy.linalg
    a = np.atleast_1d(np.asarray(a, dtype=float))
    K, _, free = fe_beam.assemble(mesh)
    dofs = mesh.element_dofs()
    n_elements = mesh.x.size - 1
    pairs = []  # (support, side, dof, sign)
    for k, node in enumerate(mesh.supports):
        if node > 0:
            pairs.append((k, LEFT, dofs[node - 1, 3], -1.0))
        if node < n_elements:
            pairs.append((k, RIGHT, dofs[node, 1], 1.0))
    loads = np.zeros((len(pairs), mesh.n_dofs))
    for i, (_, _, dof, _) in enumerate(pairs):
        loads[i, dof] = 1.0
    solution = np.zeros_like(loads)
    solution[:, free] = scipy.linalg.solve(K, loads[:, free].T, assume_a="sym").T
    values = fe_beam.interpolate(mesh, solution, a).T  # (n_pairs, n_a)
    out = np.zeros((len(mesh.supports), 2, a.size))
    for i, (k, side, _, sign) in enumerate(pairs):
        out[k, side] = sign * values[i]
    return out


def deck_ends(supports: np.ndarray, separate_decks: bool) -> tuple[DeckEnd, ...]:
    """The deck ends over `supports` [m]: the two outer ends, and with `separate_decks` (a series
    of simply supported spans) a joint at every intermediate support."""
    n = len(supports)
    ends = [DeckEnd("deck start (abutment)", 0, float(supports[0]), (RIGHT,))]
    if separate_decks:
        for k in range(1, n - 1):
            ends.append(DeckEnd(f"joint between spans {k} and {k + 1}", k, float(supports[k]), (LEFT, RIGHT)))
    ends.append(DeckEnd("deck end (abutment)", n - 1, float(supports[-1]), (LEFT,)))
    return tuple(ends)


def horizontal_line(rotations: np.ndarray, end: DeckEnd, h: float) -> np.ndarray:
    """Influence line of delta_H at `end` [m/N]: h times the rotation, summed over a joint's sides."""
    return h * sum(rotations[end.support, side] for side in end.sides)


def vertical_lines(rotations: np.ndarray, end: DeckEnd, c: float) -> list[np.ndarray]:
    """Influence lines of delta_V at `end` [m/N]: c theta at an abutment, c (theta_1 - theta_2)
    in both senses at a joint."""
    if len(end.sides) == 1:
        return [c * rotations[end.support, end.sides[0]]]
    difference = c * (rotations[end.support, LEFT] - rotations[end.support, RIGHT])
    return [difference, -difference]


def _worst(lines: list[np.ndarray], a: np.ndarray, alpha: float, models: tuple[str, ...]) -> tuple[float, str, float]:
    best = (-np.inf, "", 0.0)
    for model in models:
        for line in lines:
            found = lm71_extreme(line[None, :], a) if model == "LM71" else sw_extreme(line[None, :], a, model)
            if alpha * found.value > best[0]:
                best = (alpha * found.value, model, found.position)
    return best


def end_displacements(
    rotations: np.ndarray,
    a: np.ndarray,
    ends: tuple[DeckEnd, ...],
    h: float | None,
    c: float | None,
    alpha: float,
    models: tuple[str, ...] = LOAD_MODELS_SIMPLE,
) -> tuple[tuple[EndDisplacement, ...], tuple[EndDisplacement, ...]]:
    """delta_H (needs h) and delta_V (needs c) at every deck end under alpha x each load model in
    its worst position [m].

    EN 1991-2:2003, 6.5.4.5.2(1) and (2).

    Args:
        rotations (ndarray): support rotation influence lines (n_supports, 2, n_a) [rad/N].
        a (ndarray): load positions of the lines [m].
        ends: the deck ends. h (float): deck top above the neutral axis [m] (None: no delta_H).
        c (float): deck length beyond the bearing [m] (None: no delta_V). alpha (float): classification factor [-].
        models (tuple): "LM71" and, on continuous decks, "SW/0".
    """
    horizontal, vertical = [], []
    for end in ends:
        if h is not None:
            value, model, position = _worst([horizontal_line(rotations, end, h)], a, alpha, models)
            horizontal.append(EndDisplacement(end, value, model, alpha, position, value / h))
        if c is not None:
            value, model, position = _worst(vertical_lines(rotations, end, c), a, alpha, models)
            vertical.append(EndDisplacement(end, max(value, 0.0), model, alpha, position, max(value, 0.0) / c if c > 0 else 0.0))
    return tuple(horizontal), tuple(vertical)


def _beam_mesh(case: Case, bridge: BridgeModel) -> fe_beam.BeamMesh:
    """The vertical-bending beam of a simply supported or continuous bridge, hinged at the
    intermediate supports of a series of simply supported spans."""
    if case.sections:  # vertical bending alone: the end rotations do not depend on torsion or lateral bending
        plain = {"lateral_bending_stiffness": None, "torsional_stiffness": None, "torsional_mass_inertia": None}
        sections = tuple(dataclasses.replace(s, **plain) for s in case.sections)
    else:
        sections = (Section(0.0, bridge.deck_length, bridge.beam.bending_stiffness, bridge.beam.mass_per_length),)
    return mesh(tuple(bridge.spans), sections, ROTATION_ELEMENTS_PER_SPAN, hinged=case.continuity == "simply_supported_spans")


#: Elements per span of the static beam. The rotation influence lines are exact on any mesh
#: (cubic between nodes, and the mesh has a node at every section change).
ROTATION_ELEMENTS_PER_SPAN = 16

_MISSING_H = (
    "needs bridge.deck_top_above_neutral_axis (height of the deck top above the neutral axis, the lever arm of the end rotation)"
)
_MISSING_C = "needs bridge.deck_end_beyond_bearing (length of the deck beyond its end bearing, which lifts as the end turns)"


def deck_end_response(case: Case, bridge: BridgeModel) -> DeckEndResponse:
    """delta_H and delta_V of every deck end of the case's bridge under alpha x LM71 and SW/0."""
    h, c = case.deck_top_above_neutral_axis, case.deck_end_beyond_bearing
    a = load_grid(bridge.deck_length)
    supports = np.concatenate([[0.0], np.cumsum(bridge.spans)])
    if bridge.kind == "modal":
        two = bridge.end_rotation_influence(a)  # (2, n_a)
        rotations = np.zeros((2, 2, a.size))
        rotations[0, RIGHT], rotations[1, LEFT] = two[0], two[1]
        ends = deck_ends(np.array([0.0, bridge.deck_length]), separate_decks=False)
    else:
        rotations = support_rotation_influence(_beam_mesh(case, bridge), a)
        ends = deck_ends(supports, separate_decks=case.continuity == "simply_supported_spans" and len(bridge.spans) > 1)
    models = LOAD_MODELS_CONTINUOUS if len(bridge.spans) > 1 and case.continuity == "continuous" else LOAD_MODELS_SIMPLE
    horizontal, vertical = end_displacements(rotations, a, ends, h, c, case.classification_factor, models)
    return DeckEndResponse(
        horizontal=horizontal,
        vertical=vertical,
        horizontal_reason="" if h is not None else _MISSING_H,
        vertical_reason="" if c is not None else _MISSING_C,
        rotations_from_modes=bridge.kind == "modal",
    )
