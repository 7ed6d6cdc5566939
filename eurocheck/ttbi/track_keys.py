"""The keys of a user track ([ttbi.track] in bridge.toml): `TRACK_KEYS` lists them, with the
source of each preset value (`PRESET_SOURCES`); `user_track` builds the `track.TrackModel` from a
preset and the values given, and lists them for the run's record."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from eurocheck.ttbi.track import TRACK_MODELS, TrackModel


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
