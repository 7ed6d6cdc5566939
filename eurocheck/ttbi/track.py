"""Track models under the wheels: the rail as a beam on discrete supports over layered foundations.

A `TrackModel` holds the whole track cross section: rail bending stiffness and mass, and every
support's springs and masses, are those of both rails together (twice the per-rail values of the
sources). Every crossing runs it as two rails, each with half of them (`track3d`; the
vertical-plane model's wheelsets press both rails equally). A rail is a chain of lumped masses at
the supports joined by cubic Hermite beam elements whose rotations are condensed statically (exact
static bending between the supports, O(n) per step); under it,
per support: a pad or fastener (k1, c1), a second mass (sleeper, or a node of the slab, itself a
beam), and for ballasted track a ballast mass on the sub-ballast; the lowest spring stands on
rigid ground on the embankments and on the deck over the bridge, where its force enters the
modal equations. On the bridge a concrete slab on its mortar bed (1e5 MN/m3, far stiffer than
anything above it) moves with the deck; a ballast bed may do the same (`ballast_moves_with_deck`,
the arrangement of seed 003 and of TTB-2D): the ballast spring then joins the sleepers to the deck.
Over an approach slab at each deck end (`approach_length`) the lowest mass carries the slab's mass
too and the lowest spring is scaled by `approach_stiffness_ratio`.

The keys of a user track ([ttbi.track] in bridge.toml) and the model built from a preset and the
values given: `track_keys`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TrackModel:
    """Whole-track values per support (spacing `spacing`) [SI]."""

    name: str
    spacing: float  # [m]
    rail_bending_stiffness: float  # [N m2], both rails
    rail_mass: float  # [kg/m], both rails
    k1: float  # pad / fastener [N/m]
    c1: float  # [N s/m]
    m2: float  # sleeper, or slab per support [kg]
    slab_bending_stiffness: float  # [N m2], 0 for sleepers
    k2: float  # ballast (ballasted) or subgrade under the slab (ballastless, embankment) [N/m]
    c2: float
    m3: float  # ballast mass per support [kg], 0 for ballastless
    k3: float  # sub-ballast (embankment) or ballast on the deck [N/m]
    c3: float
    slab_on_deck: bool  # the slab moves with the deck over the bridge
    source: str
    ballast_moves_with_deck: bool = False  # over the bridge the ballast mass is the deck's (in its mass)
    approach_length: float = 0.0  # approach slab at each deck end [m]
    approach_mass_per_length: float = 0.0  # its mass, on the lowest track mass there [kg/m]
    approach_stiffness_ratio: float = 1.0  # lowest spring over the approach slab / on the embankment
    #: the 3D model's lateral values (eurocheck.ttbi.track3d), whole track as the fields above; 0:
    #: none given (the vertical model does not use them; the 3D model refuses such a track)
    rail_lateral_bending_stiffness: float = 0.0  # [N m2], both rails, about the rails' vertical axes
    lateral_k1: float = 0.0  # lateral (transversal) fastener stiffness [N/m]
    lateral_c1: float = 0.0  # [N s/m]
    #: ballasted track in 3D: the sleeper's lateral support by the ballast, per sleeper [N/m], [N s/m]
    ballast_lateral_k: float = 0.0
    ballast_lateral_c: float = 0.0

    @property
    def ballasted(self) -> bool:
        """Three levels (rail, sleeper, ballast) rather than two (rail, slab)."""
        return self.m3 > 0

    @property
    def mass_on_deck(self) -> float:
        """Mass per length of the track model's own masses over the deck [kg/m] (the rest of the
        track must be in the bridge's mass)."""
        sleepers = 0.0 if self.slab_on_deck else self.m2 / self.spacing
        ballast = self.m3 / self.spacing if self.ballasted and not self.ballast_moves_with_deck else 0.0
        return self.rail_mass + sleepers + ballast


#: Second moment of area about the vertical axis of the 60 kg/m rail of the table that gives
#: Zhai's rail values (E 2.059e11 Pa, 60.64 kg/m, I_y 3.217e-5 m4): I_z = 5.24e-6 m4, Hindawi Adv.
#: Civ. Eng. 2021, 8847633, Table 2 [public, verify]. The ballasted preset's lateral bending in 3D.
RAIL_60KG_LATERAL_I = 5.24e-6

#: The sleeper's lateral support by the ballast in the ballasted preset for the 3D model, per
#: sleeper [N/m], [N s/m] [assumed]: neither the seeds nor a public table found here give them, so
#: they are listed as assumed defaults in every run that uses them and a user value replaces them
#: (ballast_lateral_stiffness_per_support, ballast_lateral_damping_per_support). The lateral
#: results on ballasted track depend on them.
BALLAST_LATERAL_K = 50e6
BALLAST_LATERAL_C = 40e3


def ballasted_zhai() -> TrackModel:
    """Ballasted track, Zhai, Wang & Lin (2004) via shared/domain/models.md [public]: rail 2 x 60.64
    kg/m, E 2.059e11 Pa, I 2 x 3.217e-5 m4; pads 6.5e7 N/m, 7.5e4 N s/m; sleepers 2 x 125.5 kg at
    0.6 m; ballast 531.4 kg per sleeper, 137.75e6 N/m, 5.88e4 N s/m; sub-ballast 77.5e6 N/m,
    3.115e4 N s/m. Per-rail (half-track) values doubled for the whole track [verify]; on the deck
    the ballast rests on the deck with the sub-ballast values [verify]. For the 3D model: the rail's
    lateral bending 2.059e11 Pa x RAIL_60KG_LATERAL_I and lateral fasteners 1.5e7 N/m, 5.0e4 N s/m
    per rail seat (both doubled), from the table of a 60 kg/m rail on fasteners in Hindawi Adv. Civ.
    Eng. 2021, 8847633, Table 2 [public, verify: that table's track is a slab track]; the sleeper's
    lateral support BALLAST_LATERAL_K, BALLAST_LATERAL_C [assumed]."""
    return TrackModel(
        "ballasted", 0.6, 2 * 2.059e11 * 3.217e-5, 2 * 60.64,
        2 * 6.5e7, 2 * 7.5e4, 2 * 125.5, 0.0,
        2 * 137.75e6, 2 * 5.88e4, 2 * 531.4, 2 * 77.5e6, 2 * 3.115e4, False,
        "Zhai, Wang & Lin (2004) via shared/domain/models.md [public; whole-track doubling verify]",
        rail_lateral_bending_stiffness=2 * 2.059e11 * RAIL_60KG_LATERAL_I, lateral_k1=2 * 1.5e7, lateral_c1=2 * 5.0e4,
        ballast_lateral_k=BALLAST_LATERAL_K, ballast_lateral_c=BALLAST_LATERAL_C,
    )  # fmt: skip


#: Second moment of area of a 60E1 (UIC60) rail about its vertical axis [m4]: EN 13674-1, 60E1,
#: I_z = 512.3 cm4 [verify] (D5.1 gives the vertical 30.038e-6 m4 only). The 3D track's lateral bending.
RAIL_60E1_LATERAL_I = 512.3e-8


def ballastless_d51() -> TrackModel:
    """Slab track of InBridge4EU D5.1 (seed 002, Tables 2-4): UIC60 rails (210 GPa, 30.038e-6 m4,
    7.676e-3 m2, 7850 kg/m3); fasteners every 0.588 m, 22.4 MN/m and 5.47 kN s/m (per rail, doubled
    [verify]); slab 2400 kg/m3, 34 GPa, A 0.96 m2, I 7.2e-3 m4, b 3.2 m; CA mortar 1e5 MN/m3 (the slab
    moves with the deck); subgrade 100 MN/m3 and 34.58 kN s/m2 over the slab width on the embankments.
    For the 3D model: transversal fasteners 40 MN/m and 40 kN s/m per rail seat (Table 3, doubled),
    the rail's lateral bending 210 GPa x RAIL_60E1_LATERAL_I per rail [verify]."""
    s, b = 0.588, 3.2
    return TrackModel(
        "ballastless", s, 2 * 210e9 * 30.038e-6, 2 * 7850 * 7.676e-3,
        2 * 22.4e6, 2 * 5.47e3, 2400 * 0.96 * s, 34e9 * 7.2e-3,
        100e6 * b * s, 34.58e3 * b * s, 0.0, 0.0, 0.0, True,
        "InBridge4EU D5.1 (seed 002) Tables 2-4 [seed; per-rail fastener values doubled, verify]",
        rail_lateral_bending_stiffness=2 * 210e9 * RAIL_60E1_LATERAL_I, lateral_k1=2 * 40e6, lateral_c1=2 * 40e3,
    )  # fmt: skip


TRACK_MODELS = {"ballasted": ballasted_zhai, "ballastless": ballastless_d51}

@dataclass(frozen=True)
class TrackMesh:
    """Support nodes x_j = x0 + j s over the route, with per-node properties and the bridge nodes."""

    model: TrackModel
    x: np.ndarray
    on_bridge: np.ndarray  # bool per node
    rigid_slab: np.ndarray  # bool per node: the second mass moves with the deck
    m1: np.ndarray  # rail mass per node [kg]
    rigid_ballast: np.ndarray  # bool per node: the third mass (ballast) moves with the deck
    k1: np.ndarray  # per node [N/m], and so on: the model's values, changed over the approach slabs
    c1: np.ndarray
    m2: np.ndarray
    k2: np.ndarray
    c2: np.ndarray
    m3: np.ndarray
    k3: np.ndarray
    c3: np.ndarray

    @property
    def n(self) -> int:
        return self.x.size


def mesh(model: TrackModel, start: float, end: float, deck_length: float) -> TrackMesh:
    """Nodes from `start` to `end` [m] aligned so that supports fall on the deck ends."""
    s = model.spacing
    first = np.floor(start / s) * s
    x = first + s * np.arange(int(np.ceil((end - first) / s)) + 1)
    on = (x >= -1e-9) & (x <= deck_length + 1e-9)
    values = {name: np.full(x.size, float(getattr(model, name))) for name in ("k1", "c1", "m2", "k2", "c2", "m3", "k3", "c3")}
    if model.approach_length > 0:
        approach = ~on & (x >= -model.approach_length - 1e-9) & (x <= deck_length + model.approach_length + 1e-9)
        mass, spring = ("m3", "k3") if model.ballasted else ("m2", "k2")
        values[mass][approach] += model.approach_mass_per_length * s
        values[spring][approach] *= model.approach_stiffness_ratio
    rigid_ballast = on & model.ballasted & model.ballast_moves_with_deck
    return TrackMesh(model, x, on, on & model.slab_on_deck, np.full(x.size, model.rail_mass * s), rigid_ballast, **values)


#: Time step times the Gershgorin bound on the highest circular frequency. Zhai's scheme with
#: psi = phi = 1/2 stays stable up to about 1.2 on the ballasted track (tested: the maxima agree
#: to 1e-4 from 0.25 to 1.2); 0.9 keeps a margin, and every run checks its governing crossing by
#: halving the step.
STABILITY_FACTOR = 0.9


def stable_time_step(track: TrackMesh, contact_stiffness: float) -> float:
    """STABILITY_FACTOR over a Gershgorin bound on the track's highest circular frequency [s]."""
    m = track.model
    s = m.spacing
    m1 = m.rail_mass * s
    # 48 EI / s^3: the largest eigenvalue of the condensed Hermite chain (16 for fourth differences)
    omega2 = [(48 * m.rail_bending_stiffness / s**3 + 2 * float(track.k1.max()) + contact_stiffness) / m1]
    if m.m2 > 0:
        omega2.append(float(np.max((48 * m.slab_bending_stiffness / s**3 + 2 * (track.k1 + track.k2)) / track.m2)))
    if m.ballasted:
        omega2.append(float(np.max(2 * (track.k2 + track.k3) / track.m3)))
    return STABILITY_FACTOR / float(np.sqrt(max(omega2)))
