"""Track models under the wheels: the rail as a beam on discrete supports over layered foundations.

Both rails are modelled together (the vertical plane carries whole axle loads): rail bending
stiffness and mass, and every support's springs and masses, are those of the whole track cross
section (twice the per-rail values of the sources). The rail is a chain of lumped masses at the
supports joined by cubic Hermite beam elements whose rotations are condensed statically (exact
static bending between the supports, O(n) per step); under it,
per support: a pad or fastener (k1, c1), a second mass (sleeper, or a node of the slab, itself a
beam), and for ballasted track a ballast mass on the sub-ballast; the lowest spring stands on
rigid ground on the embankments and on the deck over the bridge, where its force enters the
modal equations. On the bridge a concrete slab on its mortar bed (1e5 MN/m3, far stiffer than
anything above it) moves with the deck; a ballast bed may do the same (`ballast_moves_with_deck`,
the arrangement of seed 003 and of TTB-2D): the ballast spring then joins the sleepers to the deck.
Over an approach slab at each deck end (`approach_length`) the lowest mass carries the slab's mass
too and the lowest spring is scaled by `approach_stiffness_ratio`.

`TRACK_KEYS` lists the keys of a user track ([ttbi.track] in bridge.toml), `user_track` builds the
model from a preset and the values given.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
# scipy.sparse is imported in the function that uses it: at the top it would cost every command line
# 0.2-0.4 s of start-up (issue 12), and most runs never call it.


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

#: Where each preset value comes from, by key stem of TRACK_KEYS (printed with the defaults).
PRESET_SOURCES = {
    "ballasted": {
        "support_spacing": "Zhai, Wang & Lin (2004): sleepers at 0.6 m",
        "rail_bending_stiffness": "Zhai, Wang & Lin (2004): E 2.059e11 Pa, I 3.217e-5 m4 per rail, two rails",
        "rail_mass": "Zhai, Wang & Lin (2004): 60.64 kg/m per rail, two rails",
        "pad_stiffness": "Zhai, Wang & Lin (2004): 6.5e7 N/m per rail seat, doubled [verify]",
        "pad_damping": "Zhai, Wang & Lin (2004): 7.5e4 N s/m per rail seat, doubled [verify]",
        "sleeper_mass": "Zhai, Wang & Lin (2004): 125.5 kg per half sleeper, doubled",
        "ballast_stiffness": "Zhai, Wang & Lin (2004): 137.75e6 N/m per rail seat, doubled [verify]",
        "ballast_damping": "Zhai, Wang & Lin (2004): 5.88e4 N s/m per rail seat, doubled [verify]",
        "ballast_mass": "Zhai, Wang & Lin (2004): 531.4 kg per rail seat, doubled [verify]",
        "subballast_stiffness": "Zhai, Wang & Lin (2004): 77.5e6 N/m per rail seat, doubled [verify]",
        "subballast_damping": "Zhai, Wang & Lin (2004): 3.115e4 N s/m per rail seat, doubled [verify]",
        "ballast_on_deck": "eurocheck preset: the ballast mass rests on the deck on the sub-ballast springs [verify]",
        "rail_lateral_bending_stiffness": "60 kg/m rail about its vertical axis, I_z = 5.24e-6 m4, E 2.059e11 Pa (Hindawi Adv. Civ. Eng. 2021, 8847633, Table 2) [public, verify], two rails",
        "lateral_pad_stiffness": "1.5e7 N/m per rail seat (Hindawi Adv. Civ. Eng. 2021, 8847633, Table 2: fasteners of a slab track) [public, verify], doubled",
        "lateral_pad_damping": "5.0e4 N s/m per rail seat (Hindawi Adv. Civ. Eng. 2021, 8847633, Table 2: fasteners of a slab track) [public, verify], doubled",
        "ballast_lateral_stiffness": "50 MN/m per sleeper [assumed: no source found; give the track's value]",
        "ballast_lateral_damping": "40 kN s/m per sleeper [assumed: no source found; give the track's value]",
    },
    "ballastless": {
        "support_spacing": "D5.1 (seed 002) Table 3: fasteners every 0.588 m",
        "rail_bending_stiffness": "D5.1 (seed 002) Table 2: UIC60, 210 GPa, 30.038e-6 m4 per rail, two rails",
        "rail_mass": "D5.1 (seed 002) Table 2: UIC60, 7850 kg/m3 x 7.676e-3 m2 per rail, two rails",
        "pad_stiffness": "D5.1 (seed 002) Table 3: 22.4 MN/m per fastener, doubled [verify]",
        "pad_damping": "D5.1 (seed 002) Table 3: 5.47 kN s/m per fastener, doubled [verify]",
        "slab_mass": "D5.1 (seed 002) Table 4: 2400 kg/m3 x 0.96 m2",
        "slab_bending_stiffness": "D5.1 (seed 002) Table 4: 34 GPa x 7.2e-3 m4",
        "subgrade_stiffness": "D5.1 (seed 002) Table 4: 100 MN/m3 x 3.2 m x 0.588 m (embankments; the slab moves with the deck)",
        "subgrade_damping": "D5.1 (seed 002) Table 4: 34.58 kN s/m per m2 x 3.2 m x 0.588 m",
        "rail_lateral_bending_stiffness": "60E1 (UIC60) about its vertical axis, EN 13674-1 I_z = 512.3 cm4 [verify], 210 GPa, two rails",
        "lateral_pad_stiffness": "D5.1 (seed 002) Table 3: transversal 40 MN/m per fastener, doubled",
        "lateral_pad_damping": "D5.1 (seed 002) Table 3: transversal 40 kN s/m per fastener, doubled",
    },
    "both": {
        "approach_slab_length": "no approach slab",
        "approach_slab_mass": "no approach slab",
        "approach_support_stiffness_ratio": "the embankment's support under the approach slab",
    },
}


@dataclass(frozen=True)
class TrackKey:
    """One key of [ttbi.track]: its stem, the TrackModel field it sets, how it is written.

    `whole` is the suffix of the whole-track form (both rails at one support, or per metre of
    track), `per_rail` the suffix of the one-rail form (halved values: doubled into the model),
    "" where there is none. A `per_length` key sets a per-support field: its value times the spacing.
    """

    stem: str
    field: str
    display_unit: str
    scale: float  # SI value / scale = the value in display_unit
    whole: str
    per_rail: str
    presets: tuple[str, ...]
    meaning: str
    per_length: bool = False
    three_d: bool = False  # a value of the 3D model's two-rail track only (listed and accepted with model = "3d")

    def names(self) -> tuple[str, ...]:
        """The key names the user may write ("stem_suffix" per form)."""
        if not self.whole and not self.per_rail:
            return (self.stem,)
        return tuple(f"{self.stem}_{suffix}" for suffix in (self.whole, self.per_rail) if suffix)


_BOTH = ("ballasted", "ballastless")
_BALLASTED = ("ballasted",)
_SLAB = ("ballastless",)

TRACK_KEYS = (
    TrackKey("support_spacing", "spacing", "m", 1.0, "", "", _BOTH, "distance between sleepers (ballasted) or fastener positions (slab)"),
    TrackKey("rail_bending_stiffness", "rail_bending_stiffness", "MN*m^2", 1e6, "per_track", "per_rail", _BOTH, "rail bending stiffness EI"),
    TrackKey("rail_mass", "rail_mass", "kg/m", 1.0, "per_track", "per_rail", _BOTH, "rail mass per metre"),
    TrackKey("pad_stiffness", "k1", "MN/m", 1e6, "per_support", "per_rail_seat", _BOTH, "rail pad or fastener stiffness"),
    TrackKey("pad_damping", "c1", "kN*s/m", 1e3, "per_support", "per_rail_seat", _BOTH, "rail pad or fastener damping"),
    TrackKey("sleeper_mass", "m2", "kg", 1.0, "per_support", "per_rail_seat", _BALLASTED, "sleeper mass with its fasteners"),
    TrackKey("ballast_stiffness", "k2", "MN/m", 1e6, "per_support", "per_rail_seat", _BALLASTED, "ballast stiffness under a sleeper"),
    TrackKey("ballast_damping", "c2", "kN*s/m", 1e3, "per_support", "per_rail_seat", _BALLASTED, "ballast damping under a sleeper"),
    TrackKey("ballast_mass", "m3", "kg", 1.0, "per_support", "per_rail_seat", _BALLASTED, "vibrating ballast mass under a sleeper"),
    TrackKey("subballast_stiffness", "k3", "MN/m", 1e6, "per_support", "per_rail_seat", _BALLASTED, "sub-ballast (and subgrade) stiffness under the ballast mass"),
    TrackKey("subballast_damping", "c3", "kN*s/m", 1e3, "per_support", "per_rail_seat", _BALLASTED, "sub-ballast damping"),
    TrackKey("slab_mass", "m2", "kg/m", 1.0, "per_length", "", _SLAB, "slab mass per metre", per_length=True),
    TrackKey("slab_bending_stiffness", "slab_bending_stiffness", "MN*m^2", 1e6, "", "", _SLAB, "slab bending stiffness EI"),
    TrackKey("subgrade_stiffness", "k2", "MN/m", 1e6, "per_support", "", _SLAB, "subgrade stiffness under the slab per support (embankments)"),
    TrackKey("subgrade_damping", "c2", "kN*s/m", 1e3, "per_support", "", _SLAB, "subgrade damping under the slab per support"),
    TrackKey("rail_lateral_bending_stiffness", "rail_lateral_bending_stiffness", "MN*m^2", 1e6, "per_track", "per_rail", _BOTH, "rail bending stiffness about the rail's vertical axis (lateral bending, 3D model)", three_d=True),
    TrackKey("lateral_pad_stiffness", "lateral_k1", "MN/m", 1e6, "per_support", "per_rail_seat", _BOTH, "lateral (transversal) fastener stiffness (3D model)", three_d=True),
    TrackKey("lateral_pad_damping", "lateral_c1", "kN*s/m", 1e3, "per_support", "per_rail_seat", _BOTH, "lateral (transversal) fastener damping (3D model)", three_d=True),
    TrackKey("ballast_lateral_stiffness", "ballast_lateral_k", "MN/m", 1e6, "per_support", "", _BALLASTED, "lateral stiffness of the ballast under a sleeper (3D model)", three_d=True),
    TrackKey("ballast_lateral_damping", "ballast_lateral_c", "kN*s/m", 1e3, "per_support", "", _BALLASTED, "lateral damping of the ballast under a sleeper (3D model)", three_d=True),
    TrackKey("approach_slab_length", "approach_length", "m", 1.0, "", "", _BOTH, "approach slab (transition zone) at each deck end"),
    TrackKey("approach_slab_mass", "approach_mass_per_length", "kg/m", 1.0, "per_length", "", _BOTH, "approach slab mass per metre, added to the lowest track mass"),  # a field per metre
    TrackKey("approach_support_stiffness_ratio", "approach_stiffness_ratio", "", 1.0, "", "", _BOTH, "lowest spring over the approach slab over its embankment value"),
)  # fmt: skip

#: ballast_on_deck values: the ballast mass on sub-ballast springs on the deck (preset), or moving with the deck
BALLAST_ON_DECK = {"sprung": False, "with_deck": True}


@dataclass(frozen=True)
class TrackValue:
    """One resolved value of a user track, for the list of inputs and defaults."""

    key: str
    text: str
    is_default: bool
    note: str


def _shown(value: float, key: TrackKey) -> str:
    number = f"{value / key.scale:.6g}"
    return f"{number} {key.display_unit}".strip()


def _key_problems(preset: str, given: dict[str, object], model_3d: bool = False) -> list[tuple[str, str, str]]:
    """Keys of the other preset, the 3D model's keys without it, and values given in both forms
    (key, expected, found)."""
    problems = []
    if not model_3d:
        for key in TRACK_KEYS:
            for name in key.names():
                if key.three_d and name in given:
                    problems.append((name, "a key of the 3D model's two-rail track, with ttbi.model = '3d'", f"'{name}' with the vertical-plane model (one averaged rail, no lateral support)"))
        given = {name: value for name, value in given.items() if not any(key.three_d and name in key.names() for key in TRACK_KEYS)}
    presets_of = {name: key.presets for key in TRACK_KEYS for name in key.names()} | {"ballast_on_deck": _BALLASTED}
    own = ", ".join(sorted(n for n, presets in presets_of.items() if preset in presets))
    for name in given:
        if name not in presets_of:
            problems.append((name, f"a key of the '{preset}' track ({own})", f"the unknown key '{name}'"))
        elif preset not in presets_of[name]:
            problems.append(
                (name, f"a key of the '{preset}' track ({own})", f"'{name}', a key of the '{presets_of[name][0]}' track")
            )
    for key in TRACK_KEYS:
        forms = [n for n in key.names() if n in given]
        if len(forms) > 1:
            problems.append((forms[1], f"one of {' or '.join(key.names())}", "both"))
    return problems


def _resolved(key: TrackKey, preset: str, base: TrackModel, given: dict[str, object], spacing: float) -> tuple[float, TrackValue]:
    """The model's value of `key` (SI, whole track per support) and how it is listed."""
    name = next((n for n in key.names() if n in given), None)
    if name is not None:
        value = float(given[name])
        doubled = bool(key.per_rail) and name.endswith(key.per_rail)
        model_value = value * (2.0 if doubled else 1.0) * (spacing if key.per_length else 1.0)
        return model_value, TrackValue(name, _shown(value, key), False, key.meaning + ("; x 2 for both rails" if doubled else ""))
    per_metre = getattr(base, key.field) / (base.spacing if key.per_length else 1.0)
    source = PRESET_SOURCES[preset].get(key.stem) or PRESET_SOURCES["both"][key.stem]
    listed = TrackValue(key.names()[0], _shown(per_metre, key), True, f"{key.meaning}; preset '{preset}': {source}")
    # a per-metre preset value stays per metre at the user's spacing
    return per_metre * (spacing if key.per_length else 1.0), listed


def _ballast_on_deck(preset: str, given: dict[str, object]) -> tuple[bool, TrackValue]:
    text = str(given.get("ballast_on_deck", "sprung"))
    with_deck = BALLAST_ON_DECK[text]
    if with_deck:
        note = (
            "the ballast mass moves with the deck (give it in the bridge mass); the ballast springs join the sleepers to the deck"
        )
    else:
        note = f"the ballast mass rests on the deck on the sub-ballast springs; preset '{preset}': {PRESET_SOURCES[preset]['ballast_on_deck']}"
    return with_deck, TrackValue("ballast_on_deck", text, "ballast_on_deck" not in given, note)


def user_track(preset: str, given: dict[str, object], model_3d: bool = False) -> tuple[TrackModel, list[TrackValue], list[tuple[str, str, str]]]:
    """The track of `preset` with the values `given` (key name: SI value, or ballast_on_deck text)
    replacing its own; the values as listed for the user; the problems (key, expected, found).
    The 3D model's keys (TrackKey.three_d) are listed with `model_3d` only (the model always
    carries their values: the vertical model does not read them)."""
    base = TRACK_MODELS[preset]()
    problems = _key_problems(preset, given, model_3d)
    spacing = float(given.get("support_spacing", base.spacing))
    fields: dict[str, object] = {}
    values: list[TrackValue] = []
    for key in TRACK_KEYS:
        if preset in key.presets:
            fields[key.field], listed = _resolved(key, preset, base, given, spacing)
            if model_3d or not key.three_d:
                values.append(listed)
    if preset == "ballasted":
        fields["ballast_moves_with_deck"], listed = _ballast_on_deck(preset, given)
        values.append(listed)
    if fields["approach_length"] == 0.0:
        for name in ("approach_slab_mass_per_length", "approach_support_stiffness_ratio"):
            if name in given:
                problems.append(
                    (name, "approach_slab_length > 0 with the approach slab's other values", "approach_slab_length = 0 m")
                )
    source = f"{len(given)} value(s) of [ttbi.track] given, the others from {base.source}"
    return dataclasses.replace(base, source=source, **fields), values, problems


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


def static_deflection(track: TrackMesh, wheel_x: np.ndarray, wheel_loads: np.ndarray) -> np.ndarray:
    """Track DOFs (rail, second, third level: 3 n) under static wheel loads on rigid ground [m].

    The stiffness of the time integration: cubic Hermite beam elements between the supports (their
    rotations condensed there, kept here as unknowns: the same solution) and the layer springs.
    Ballast that moves with the deck stands on the (rigid) ground here.
    """
    from eurocheck.bridges.fe_beam import element_matrices

    m = track.model
    n = track.n
    s = m.spacing
    rows, cols, vals = [], [], []

    def add(i, j, v):
        rows.append(i)
        cols.append(j)
        vals.append(v)

    # DOFs: w rail 0..n-1, level 2 n..2n-1, level 3 2n..3n-1, rail rotations 3n.., slab rotations 4n..
    for level, EI in ((0, m.rail_bending_stiffness), (1, m.slab_bending_stiffness)):
        if EI == 0:
            for j in range(n):
                add((3 + level) * n + j, (3 + level) * n + j, 1.0)  # unused rotations
            continue
        k, _ = element_matrices(EI, 1.0, s)
        for e in range(n - 1):
            dofs = [level * n + e, (3 + level) * n + e, level * n + e + 1, (3 + level) * n + e + 1]
            for a_, p in enumerate(dofs):
                for b_, q in enumerate(dofs):
                    add(p, q, k[a_, b_])

    def spring(a, b, k):
        add(a, a, k)
        if b is not None:
            add(b, b, k)
            add(a, b, -k)
            add(b, a, -k)

    for j in range(n):
        spring(j, n + j, track.k1[j])
        if m.ballasted and not track.rigid_ballast[j]:
            spring(n + j, 2 * n + j, track.k2[j])
            spring(2 * n + j, None, track.k3[j])
        else:
            spring(n + j, None, track.k2[j])
            add(2 * n + j, 2 * n + j, 1.0)  # unused or grounded third level
    import scipy.sparse
    import scipy.sparse.linalg

    K = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(5 * n, 5 * n))
    f = np.zeros(5 * n)
    for x, Q in zip(wheel_x, wheel_loads):
        i, weights = _element(track, x)
        for dof, w in zip((i, 3 * n + i, i + 1, 3 * n + i + 1), weights):
            f[dof] += Q * w  # work-equivalent forces and moments
    solution = scipy.sparse.linalg.spsolve(K.tocsc(), f)
    return solution[: 3 * n], solution[3 * n : 4 * n]


def _element(track: TrackMesh, x: float) -> tuple[int, tuple[float, float, float, float]]:
    """The rail element holding x and the Hermite weights of (w_i, theta_i, w_i+1, theta_i+1)."""
    h = track.model.spacing
    i = int(np.clip(np.floor((x - track.x[0]) / h), 0, track.n - 2))
    xi = (x - track.x[0]) / h - i
    x2, x3 = xi * xi, xi**3
    return i, (1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2))


def rail_height(track: TrackMesh, z_rail: np.ndarray, theta: np.ndarray, x: float) -> float:
    """Rail deflection at x by Hermite interpolation of the nodal deflections and rotations [m]."""
    i, (a, b, c, d) = _element(track, x)
    return float(a * z_rail[i] + b * theta[i] + c * z_rail[i + 1] + d * theta[i + 1])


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
