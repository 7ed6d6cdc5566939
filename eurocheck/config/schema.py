"""The bridge.toml schema: every key, its kind, its default and where the default comes from.

Quantities are written as strings with units ("20 m", "15 t/m") and held in SI floats after
validation. Defaults that stand for an engineering choice are recorded by `loader` so that the
report and the terminal can say which values the user did not give.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Optional

import numpy as np
from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Tag, model_validator
from pydantic_core import PydanticCustomError

from eurocheck import units
from eurocheck.config.magnitudes import Range
from eurocheck.codes.en1991_2 import MATERIALS
from eurocheck.trains.catalogue_trains import catalogue_names
from eurocheck.trains.hslm import HSLM_A_NAMES
from eurocheck.ttbi.catalogue import VEHICLE_NAMES


def problem(expected: str, found: str, key: str = "") -> PydanticCustomError:
    """A validation error that carries the 'expected' and 'found' parts of the message, and the
    key inside the table it concerns when a table-level check finds it."""
    return PydanticCustomError("eurocheck", "{found}", {"expected": expected, "found": found, "key": key})


def _quantity(kind: units.Kind, what: str, low: str, high: str, example: str = "", word: str | None = None):
    """A field given as a quantity string of `kind`, held as its SI magnitude, which must lie in
    the plausible range `low` to `high` (inclusive; written with units, as the docs show them);
    `word`: a text the field also takes, held as given."""
    bounds = Range(what, kind, low, high, example)
    expected = bounds.expected + (f', or "{word}"' if word is not None else "")

    def parse(value: object) -> float | str:
        if word is not None and value == word:
            return word
        try:
            number = units.parse_quantity(value, kind)
        except units.QuantityError as exc:
            raise problem(expected, str(exc)) from None
        if not bounds.holds(number):
            raise problem(expected, bounds.found(value, number))
        return number

    extra = {"kind": kind.name, "example": bounds.sample, "expected": expected}
    held = float if word is None else float | Literal[word]
    return Annotated[held, BeforeValidator(parse), bounds, Field(json_schema_extra=extra)]


def _non_blank(value: str) -> str:
    if not value.strip():
        raise problem("a text that is not empty or only spaces", repr(value))
    return value


#: a name, a reason, a path: text that says something
Text = Annotated[str, AfterValidator(_non_blank)]

# The plausible ranges (docs/input.md lists them, from `magnitudes.ranges_table`): wide enough for
# every real railway bridge and vehicle (seed 000's 3300 m suspension span; frequencies down to
# 0.01 Hz for the lowest modes of long spans), narrow enough to refuse '1e300 m' and '1e-300 Hz'.
_DECK_LENGTH = "175 km"  # 50 spans of 3500 m
Span = _quantity(units.LENGTH, "a span", "1 m", "3500 m")
Position = _quantity(units.LENGTH, "a position along the deck", "0 m", _DECK_LENGTH)
DeckMassPerLength = _quantity(units.MASS_PER_LENGTH, "a mass per length of the deck", "100 kg/m", "500 t/m")
DeckBendingStiffness = _quantity(units.BENDING_STIFFNESS, "a bending stiffness of the deck", "1 MN*m^2", "1e8 GN*m^2")
TorsionalStiffness = _quantity(units.TORSIONAL_STIFFNESS, "a torsional stiffness of the deck", "1 MN*m^2", "1e8 GN*m^2")
TorsionalMassInertia = _quantity(units.ROTARY_INERTIA_PER_LENGTH, "a torsional mass inertia of the deck", "0.01 t*m^2/m", "1e6 t*m^2/m")
BridgeFrequency = _quantity(units.FREQUENCY, "a frequency of the bridge", "0.01 Hz", "200 Hz")
CrossPosition = _quantity(units.LENGTH, "a lateral or vertical position from the shear centre", "-50 m", "50 m", "1.5 m")
Speed = _quantity(units.SPEED, "a speed", "1 km/h", "600 km/h")
AnalysisSpeed = _quantity(units.SPEED, "a speed (up to 1.2 x 600 km/h)", "1 km/h", "720 km/h")
SpeedStep = _quantity(units.SPEED, "a speed step", "0.1 km/h", "720 km/h", "5 km/h")
AxleOffset = _quantity(units.LENGTH, "an axle offset from the first axle", "0 m", "8 km", "3 m")
AxleLoad = _quantity(units.FORCE, "an axle load", "1 kN", "1 MN")
#: damping ratios above 20 % are far outside bridge practice: almost surely '1' meant '1 %'
DampingRatio = _quantity(units.RATIO, "a damping ratio", "0 %", "20 %")
VehicleMass = _quantity(units.MASS, "a mass of a vehicle part", "1 kg", "500 t")
OptionalVehicleMass = _quantity(units.MASS, "a mass of a vehicle part", "0 kg", "500 t")
VehiclePitchInertia = _quantity(units.ROTARY_INERTIA, "a pitch inertia of a vehicle part", "1 kg*m^2", "1e10 kg*m^2")
SpringStiffness = _quantity(units.STIFFNESS, "a spring stiffness", "1 kN/m", "100 GN/m")
DamperCoefficient = _quantity(units.DAMPING_COEFFICIENT, "a damping coefficient", "0 N*s/m", "1 GN*s/m")
VehicleLength = _quantity(units.LENGTH, "a length of a vehicle", "0.5 m", "100 m")
VehicleRotaryInertia = _quantity(units.ROTARY_INERTIA, "a roll or yaw inertia of a vehicle part", "1 kg*m^2", "1e10 kg*m^2")
VehicleHeight = _quantity(units.LENGTH, "a height above rail or a lateral semi-spacing in a vehicle", "0 m", "6 m", "1.7 m")
RollStiffness = _quantity(units.Kind("a roll stiffness", "N*m", "2 MN*m/rad"), "an anti-roll bar stiffness", "0 N*m", "1e10 N*m")
TrackMass = _quantity(units.MASS, "a mass of a track part", "1 kg", "100 t")
TrackMassPerLength = _quantity(units.MASS_PER_LENGTH, "a mass per length of a track part", "1 kg/m", "500 t/m", "60 kg/m")
RailBendingStiffness = _quantity(units.BENDING_STIFFNESS, "a bending stiffness of the rails", "0.1 MN*m^2", "1 GN*m^2", "6.3 MN*m^2")


#: the largest gap between consecutive axles (or sprung masses) of a train given in bridge.toml:
#: real trains have at most about 20 m between axles; more is a typing mistake ('3 km' for '3 m')
MAX_AXLE_GAP = "100 m"


def _check_axle_spacing(offsets: list[float], key: str) -> None:
    gaps = np.diff(np.sort(np.asarray(offsets, dtype=float)))
    limit = units.parse_quantity(MAX_AXLE_GAP, units.LENGTH)
    if gaps.size and gaps.max() > limit:
        raise problem(f"consecutive axles at most {MAX_AXLE_GAP} apart", f"a gap of {gaps.max():g} m", key)


def _pair(value: object) -> object:
    """TOML has no tuples: an [offset, load] list becomes the pair (strict mode takes no list)."""
    return tuple(value) if isinstance(value, list) else value


class _Section(BaseModel):
    #: strict: no "true" for true, no "5" for 5, no 1 for true (TOML has its own types);
    #: no NaN or infinity in plain numbers
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class Project(_Section):
    name: Text
    reference: str = ""
    engineer: str = ""
    client: str = ""


class SectionInput(_Section):
    """Section properties over part of the deck (they replace the uniform values there)."""

    start: Position
    end: Position
    bending_stiffness: DeckBendingStiffness
    mass_per_length: DeckMassPerLength
    torsional_stiffness: Optional[TorsionalStiffness] = None
    torsional_mass_inertia: Optional[TorsionalMassInertia] = None
    lateral_bending_stiffness: Optional[DeckBendingStiffness] = None

    @model_validator(mode="after")
    def _ordered(self):
        if self.end <= self.start:
            raise problem("end > start", f"start = {self.start:g} m, end = {self.end:g} m")
        return self


#: keys each bridge type accepts besides type, material and damping
_TYPE_KEYS = {
    "simply_supported": {"span", "mass_per_length", "bending_stiffness", "natural_frequency"},
    "continuous": {"spans", "mass_per_length", "bending_stiffness", "sections", "continuity", "elements_per_span"},
    "modal": {"spans", "modes_file", "reduced_model", "determinant_length", "lateral_frequency"},
}
#: torsion, lateral bending and the tracks' positions: beam bridges only (a modal bridge brings
#: its own rail-level shapes)
_BEAM_3D_KEYS = {
    "torsional_stiffness",
    "torsional_mass_inertia",
    "lateral_bending_stiffness",
    "tracks",
    "mass_centre_offset",
    "mass_centre_height",
}
for _keys in (_TYPE_KEYS["simply_supported"], _TYPE_KEYS["continuous"]):
    _keys |= _BEAM_3D_KEYS
_COMMON_KEYS = {"type", "material", "damping", "deck_top_above_neutral_axis", "deck_end_beyond_bearing", "lateral_wind_load"}


class Bridge(_Section):
    type: Literal["simply_supported", "continuous", "modal"]
    span: Optional[Span] = None
    spans: Optional[Annotated[list[Span], Field(min_length=1, max_length=50)]] = None
    mass_per_length: Optional[DeckMassPerLength] = None
    bending_stiffness: Optional[DeckBendingStiffness] = None
    natural_frequency: Optional[BridgeFrequency] = None
    sections: Optional[Annotated[list[SectionInput], Field(min_length=1)]] = None
    continuity: Literal["continuous", "simply_supported_spans"] = "continuous"
    elements_per_span: Optional[Annotated[int, Field(ge=2, le=200)]] = None
    modes_file: Optional[Text] = None
    reduced_model: Optional[Text] = None  # modal bridges: a Craig-Bampton .npz file instead of modes_file (docs/modal-file.md)
    determinant_length: Optional[_quantity(units.LENGTH, "a determinant length", "1 m", "7000 m")] = None
    lateral_frequency: Optional[BridgeFrequency] = None  # modal bridges: first lateral mode of the span, from the FE program
    material: Literal[MATERIALS]  # type: ignore[valid-type]
    damping: Optional[DampingRatio] = None
    torsional_stiffness: Optional[TorsionalStiffness] = None  # GJ [N m2]
    torsional_mass_inertia: Optional[TorsionalMassInertia] = None  # about the shear centre [kg m2/m]
    lateral_bending_stiffness: Optional[DeckBendingStiffness] = None  # EI about the vertical axis [N m2]
    tracks: Optional[Annotated[list[CrossPosition], Field(min_length=1, max_length=8)]] = None  # track centrelines from the shear centre [m]
    mass_centre_offset: Optional[CrossPosition] = None  # lateral offset of the deck's mass centre from the shear centre [m]
    mass_centre_height: Optional[CrossPosition] = None  # height of the deck's mass centre above the shear centre [m]
    deck_top_above_neutral_axis: Optional[_quantity(units.LENGTH, "a height above the neutral axis", "1 mm", "50 m", "0.5 m")] = None  # EN 1991-2 6.5.4.5.2: lever arm of the end rotation [m]
    deck_end_beyond_bearing: Optional[_quantity(units.LENGTH, "a deck length beyond the bearing", "0 m", "50 m", "0.3 m")] = None  # deck length beyond the end bearing (uplift) [m]
    lateral_wind_load: Optional[_quantity(units.FORCE_PER_LENGTH, "a wind load per length", "1 N/m", "1000 kN/m", "3 kN/m")] = None  # horizontal wind on deck and train [N/m]

    @model_validator(mode="after")
    def _keys_of_type(self):
        allowed = _TYPE_KEYS[self.type] | _COMMON_KEYS
        given = {k for k in self.model_fields_set if getattr(self, k) is not None}
        wrong = sorted(given - allowed)
        missing = "nothing: the key is missing"
        if wrong:
            raise problem(f"no such key for type = '{self.type}' (its keys: {', '.join(sorted(allowed))})", f"'{wrong[0]}', a key of another bridge type", wrong[0])
        if self.type == "simply_supported":
            if self.span is None:
                raise problem("a length such as '20 m'", missing, "span")
            if self.mass_per_length is None:
                raise problem("a mass per length such as '15 t/m'", missing, "mass_per_length")
            stiffness = [k for k in ("bending_stiffness", "natural_frequency") if getattr(self, k) is not None]
            if len(stiffness) != 1:
                raise problem("exactly one of 'bending_stiffness' or 'natural_frequency'", "both" if stiffness else "neither")
        elif self.type == "continuous":
            if self.spans is None:
                raise problem("a list of span lengths such as ['20 m', '25 m']", missing, "spans")
            if self.sections is None and (self.bending_stiffness is None or self.mass_per_length is None):
                raise problem("'bending_stiffness' and 'mass_per_length' for the whole deck, or [[bridge.sections]] covering it", "neither")
        elif self.type == "modal":
            if self.modes_file is None and self.reduced_model is None:
                raise problem("a CSV file of frequencies and mode shapes, or 'reduced_model', a Craig-Bampton .npz file (docs/modal-file.md)", missing, "modes_file")
            if self.modes_file is not None and self.reduced_model is not None:
                raise problem("one of 'modes_file' (a modes CSV) or 'reduced_model' (a Craig-Bampton .npz file), not both", "both", "reduced_model")
            if self.spans is None:
                raise problem("the span lengths along the track such as ['55 m'] (for the per-span limits)", missing, "spans")
        if (self.torsional_stiffness is None) != (self.torsional_mass_inertia is None):
            given, other = ("torsional_stiffness", "torsional_mass_inertia") if self.torsional_stiffness is not None else ("torsional_mass_inertia", "torsional_stiffness")
            raise problem(f"'{other}' together with '{given}' (torsion needs both)", missing, other)
        return self


class Track(_Section):
    type: Literal["ballasted", "ballastless"]
    maintenance: Literal["standard", "careful"] = "standard"
    cover_depth: Optional[_quantity(units.LENGTH, "a depth of cover", "0 m", "50 m", "1.5 m")] = None
    existing_twist: Optional[_quantity(units.LENGTH, "a twist over 3 m", "0 mm", "200 mm", "1 mm")] = None  # the track's own twist over 3 m (EN 1990 A2.4.4.2.2(3)) [m]
    #: EN 1991-2 6.5.4.5.2(1): the deck-end displacement delta_H is limited to 8 mm where the combined
    #: response of track and structure is taken into account, 10 mm where it is neglected
    combined_track_bridge_response: bool = True


class Line(_Section):
    max_speed: Speed
    classification_factor: Annotated[float, Field(gt=0.0, le=2.0)] = 1.0
    heavy_traffic: bool = False
    comfort_level: Literal["very good", "good", "acceptable"] = "very good"
    radius: Optional[_quantity(units.LENGTH, "a radius of the line", "10 m", "1000 km", "1200 m")] = None  # horizontal radius of a curved line [m]
    cant: Optional[_quantity(units.LENGTH, "a cant", "0 mm", "300 mm", "100 mm")] = None  # cant of a curved line [m]


class Analysis(_Section):
    method: Literal["moving_load", "ttbi"]
    speed_min: Optional[AnalysisSpeed] = None
    speed_max: Optional[AnalysisSpeed] = None
    speed_step: Optional[SpeedStep] = None
    resonance_refinement: bool = True
    modes: Optional[Annotated[int, Field(ge=1, le=200)]] = None
    output_points: Optional[Annotated[list[Position], Field(min_length=1)]] = None


class CustomVehicle(_Section):
    """A train of identical sprung masses (the simplest vehicle), one per axle offset."""

    name: Text
    sprung_mass: VehicleMass
    stiffness: SpringStiffness
    damping: DamperCoefficient
    unsprung_mass: OptionalVehicleMass = 0.0
    offsets: Annotated[list[AxleOffset], Field(min_length=1)] = [0.0]

    @model_validator(mode="after")
    def _spacing(self):
        _check_axle_spacing(self.offsets, "offsets")
        return self


class CustomCars(_Section):
    """A train of identical conventional cars: a carbody on two bogies of two wheelsets each."""

    name: Text
    cars: Annotated[int, Field(ge=1, le=40)] = 1
    car_length: VehicleLength  # first axle to first axle of the next car
    bogie_distance: VehicleLength  # bogie centre to bogie centre
    wheelbase: VehicleLength
    carbody_mass: VehicleMass
    carbody_pitch_inertia: VehiclePitchInertia
    bogie_mass: VehicleMass
    bogie_pitch_inertia: VehiclePitchInertia
    wheelset_mass: VehicleMass
    primary_stiffness: SpringStiffness  # per wheelset
    primary_damping: DamperCoefficient
    secondary_stiffness: SpringStiffness  # per bogie
    secondary_damping: DamperCoefficient
    source: Text = "custom vehicle in bridge.toml"
    # 3D car (all of CUSTOM_CAR_3D_KEYS, or none: a vertical-plane car); per wheelset / per bogie
    carbody_roll_inertia: Optional[VehicleRotaryInertia] = None
    carbody_yaw_inertia: Optional[VehicleRotaryInertia] = None
    carbody_cg_height: Optional[VehicleHeight] = None
    bogie_roll_inertia: Optional[VehicleRotaryInertia] = None
    bogie_yaw_inertia: Optional[VehicleRotaryInertia] = None
    bogie_cg_height: Optional[VehicleHeight] = None
    wheelset_roll_inertia: Optional[VehicleRotaryInertia] = None
    wheelset_yaw_inertia: Optional[VehicleRotaryInertia] = None
    wheelset_cg_height: Optional[VehicleHeight] = None
    primary_stiffness_x: Optional[SpringStiffness] = None
    primary_stiffness_y: Optional[SpringStiffness] = None
    primary_damping_x: Optional[DamperCoefficient] = None
    primary_damping_y: Optional[DamperCoefficient] = None
    primary_semi_spacing: Optional[VehicleHeight] = None
    primary_height: Optional[VehicleHeight] = None
    secondary_stiffness_x: Optional[SpringStiffness] = None
    secondary_stiffness_y: Optional[SpringStiffness] = None
    secondary_damping_x: Optional[DamperCoefficient] = None
    secondary_damping_y: Optional[DamperCoefficient] = None
    secondary_semi_spacing: Optional[VehicleHeight] = None
    secondary_height: Optional[VehicleHeight] = None
    anti_roll_stiffness: Optional[RollStiffness] = None  # per bogie, optional in 3D
    yaw_damping: Optional[DamperCoefficient] = None  # per bogie (the pair), optional in 3D
    yaw_damper_semi_spacing: Optional[VehicleHeight] = None

    @model_validator(mode="after")
    def _fits(self):
        if self.bogie_distance + self.wheelbase > self.car_length:
            raise problem("bogie_distance + wheelbase within car_length", f"{self.bogie_distance + self.wheelbase:g} m > {self.car_length:g} m")
        return self

    @model_validator(mode="after")
    def _complete_3d(self):
        given = [key for key in CUSTOM_CAR_3D_KEYS + CUSTOM_CAR_3D_OPTIONAL if getattr(self, key) is not None]
        missing = [key for key in CUSTOM_CAR_3D_KEYS if getattr(self, key) is None]
        if given and missing:
            raise problem(f"a 3D car with all of {', '.join(CUSTOM_CAR_3D_KEYS)}", f"{', '.join(missing)} missing")
        if (self.yaw_damping is None) != (self.yaw_damper_semi_spacing is None):
            raise problem("yaw_damping with yaw_damper_semi_spacing", "only one of them")
        return self


#: Keys a 3D [[ttbi.cars]] entry must give (all or none); CUSTOM_CAR_3D_OPTIONAL may join them.
CUSTOM_CAR_3D_KEYS = tuple(f"{part}_{what}" for part in ("carbody", "bogie", "wheelset") for what in ("roll_inertia", "yaw_inertia", "cg_height")) + tuple(
    f"{stage}_{what}" for stage in ("primary", "secondary") for what in ("stiffness_x", "stiffness_y", "damping_x", "damping_y", "semi_spacing", "height")
)
CUSTOM_CAR_3D_OPTIONAL = ("anti_roll_stiffness", "yaw_damping", "yaw_damper_semi_spacing")


_TrackStiffness = SpringStiffness
_TrackDamping = DamperCoefficient
_TrackMass = TrackMass


class TrackInput(_Section):
    """A user track, [ttbi.track]: a preset and any of its values replaced (keys in
    eurocheck.ttbi.track_keys.TRACK_KEYS; "per_support" = both rails at one sleeper or fastener
    position, "per_rail_seat" = one rail there, "per_rail" / "per_track" per metre)."""

    preset: Optional[Literal["ballasted", "ballastless"]] = None  # default: [track].type
    support_spacing: Optional[_quantity(units.LENGTH, "a support spacing", "0.1 m", "5 m", "0.6 m")] = None
    rail_bending_stiffness_per_track: Optional[RailBendingStiffness] = None
    rail_bending_stiffness_per_rail: Optional[RailBendingStiffness] = None
    rail_mass_per_track: Optional[TrackMassPerLength] = None
    rail_mass_per_rail: Optional[TrackMassPerLength] = None
    pad_stiffness_per_support: Optional[_TrackStiffness] = None
    pad_stiffness_per_rail_seat: Optional[_TrackStiffness] = None
    pad_damping_per_support: Optional[_TrackDamping] = None
    pad_damping_per_rail_seat: Optional[_TrackDamping] = None
    sleeper_mass_per_support: Optional[_TrackMass] = None
    sleeper_mass_per_rail_seat: Optional[_TrackMass] = None
    ballast_stiffness_per_support: Optional[_TrackStiffness] = None
    ballast_stiffness_per_rail_seat: Optional[_TrackStiffness] = None
    ballast_damping_per_support: Optional[_TrackDamping] = None
    ballast_damping_per_rail_seat: Optional[_TrackDamping] = None
    ballast_mass_per_support: Optional[_TrackMass] = None
    ballast_mass_per_rail_seat: Optional[_TrackMass] = None
    subballast_stiffness_per_support: Optional[_TrackStiffness] = None
    subballast_stiffness_per_rail_seat: Optional[_TrackStiffness] = None
    subballast_damping_per_support: Optional[_TrackDamping] = None
    subballast_damping_per_rail_seat: Optional[_TrackDamping] = None
    slab_mass_per_length: Optional[TrackMassPerLength] = None
    slab_bending_stiffness: Optional[_quantity(units.BENDING_STIFFNESS, "a bending stiffness of the track slab", "0.1 MN*m^2", "1000 GN*m^2", "245 MN*m^2")] = None
    subgrade_stiffness_per_support: Optional[_TrackStiffness] = None
    subgrade_damping_per_support: Optional[_TrackDamping] = None
    rail_lateral_bending_stiffness_per_track: Optional[RailBendingStiffness] = None  # the 3D model's two-rail track only
    rail_lateral_bending_stiffness_per_rail: Optional[RailBendingStiffness] = None
    lateral_pad_stiffness_per_support: Optional[_TrackStiffness] = None
    lateral_pad_stiffness_per_rail_seat: Optional[_TrackStiffness] = None
    lateral_pad_damping_per_support: Optional[_TrackDamping] = None
    lateral_pad_damping_per_rail_seat: Optional[_TrackDamping] = None
    ballast_lateral_stiffness_per_support: Optional[_TrackStiffness] = None  # the 3D model's ballasted track: the sleeper's sway
    ballast_lateral_damping_per_support: Optional[_TrackDamping] = None
    ballast_on_deck: Optional[Literal["sprung", "with_deck"]] = None
    approach_slab_length: Optional[_quantity(units.LENGTH, "an approach slab length", "0 m", "1 km", "5 m")] = None
    approach_slab_mass_per_length: Optional[_quantity(units.MASS_PER_LENGTH, "a mass per length of the approach slab", "0 kg/m", "500 t/m", "2 t/m")] = None
    approach_support_stiffness_ratio: Optional[Annotated[float, Field(gt=0.0, le=100.0)]] = None

    def given(self) -> dict[str, object]:
        """The values given, by key name (SI), without the preset."""
        return self.model_dump(exclude_none=True, exclude={"preset"})

    def __str__(self) -> str:
        return f"user track (preset {self.preset})" if self.preset else "user track"


#: the tags of the ttbi.track union: the loader leaves them out of key paths
TRACK_UNION_TAGS = ("track name", "track table")


def _track_form(value: object) -> str:
    return TRACK_UNION_TAGS[1] if isinstance(value, (dict, TrackInput)) else TRACK_UNION_TAGS[0]


def _slope(value: object) -> object:
    """'1:40' -> 0.025; a number stays as it is (a slope or a conicity, tan of the angle [-])."""
    if isinstance(value, str):
        parts = value.split(":")
        try:
            rise, run = (float(part) for part in parts) if len(parts) == 2 else (math.nan, math.nan)
        except ValueError:
            rise = run = math.nan
        if not (math.isfinite(rise) and math.isfinite(run) and run > 0.0 and rise >= 0.0):
            raise problem("a ratio such as '1:40' or a number such as 0.025", repr(value))
        return rise / run
    if isinstance(value, int) and not isinstance(value, bool):
        if abs(value) > 1e300:  # float() of a TOML integer of hundreds of digits overflows
            raise problem("a ratio such as '1:40' or a number such as 0.025", f"an integer of {len(str(abs(value)))} digits")
        return float(value)
    return value


#: a slope as '1:40' or as its tangent 0.025 [-]
Slope = Annotated[float, BeforeValidator(_slope), Field(ge=0.0, le=0.1)]
Conicity = Annotated[float, BeforeValidator(_slope), Field(gt=0.0, le=0.5)]
ANGLE = units.Kind("an angle", "rad", "75 deg")


class WheelRailInput(_Section):
    """[ttbi.wheel_rail]: the wheel-rail pair of the 3D model (ttbi.model = "3d"); defaults in
    eurocheck.config.wheel_rail_inputs, recorded with their sources."""

    wheel: Text = "S1002"  # "S1002", "conical" or a CSV file (y, r columns with units)
    conicity: Optional[Conicity] = None  # "conical" only: tan of the tread angle [-]
    flange_angle: Optional[_quantity(ANGLE, "a flange angle to the horizontal", "30 deg", "89 deg")] = None  # "conical" only [rad]
    rail: Text = "60E1"  # "60E1", "crown" or a CSV file (y, z columns with units)
    rail_inclination: Slope = 1.0 / 40.0  # tan of the rail cant towards the track centre [-]
    gauge: _quantity(units.LENGTH, "a track gauge", "900 mm", "1700 mm", "1435 mm") = 1.435
    back_to_back: _quantity(units.LENGTH, "a wheelset back-to-back distance", "800 mm", "1650 mm", "1360 mm") = 1.360
    friction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.3  # wheel-rail friction coefficient [-]
    saturation: Literal["shen-hedrick-elkins", "polach"] = "shen-hedrick-elkins"

    @model_validator(mode="after")
    def _wheelset_fits(self):
        if self.back_to_back >= self.gauge:
            raise problem("a back-to-back distance below the gauge", f"back_to_back = {self.back_to_back * 1e3:g} mm, gauge = {self.gauge * 1e3:g} mm", "back_to_back")
        return self


class TTBI(_Section):
    """The train-track-bridge interaction analysis (analysis.method = "ttbi")."""

    #: "vertical": one averaged rail, vehicles in bounce and pitch; "3d": two rails, lateral, roll
    #: and yaw, wheel-rail contact with creep ([ttbi.wheel_rail])
    model: Literal["vertical", "3d"] = "vertical"
    track: Annotated[
        Annotated[Literal["none", "ballasted", "ballastless"], Tag(TRACK_UNION_TAGS[0])] | Annotated[TrackInput, Tag(TRACK_UNION_TAGS[1])],
        Discriminator(_track_form),
    ] = "none"
    contact: Literal["hertz", "rigid"] = "hertz"
    irregularity: str = "none"
    profile_file: Optional[Text] = None
    realisations: Annotated[int, Field(ge=1, le=50)] = 3
    seed: Annotated[int, Field(ge=0, le=2**32 - 1)] = 1
    approach: _quantity(units.LENGTH, "an approach length", "1 m", "10 km", "100 m") = 100.0
    vehicles: list[CustomVehicle] = []
    cars: list[CustomCars] = []
    wheel_rail: Optional[WheelRailInput] = None
    #: model = "3d": a constant curve with cant over the whole model (absent: straight track)
    #: "straight": straight track on a curved line (absent: line.radius with model = "3d")
    curve_radius: Optional[_quantity(units.LENGTH, "a curve radius of the TTBI track", "100 m", "1000 km", "3000 m", word="straight")] = None
    curve_direction: Literal["right", "left"] = "right"
    cant: Optional[_quantity(units.LENGTH, "a cant of the TTBI track", "0 mm", "300 mm", "100 mm")] = None
    #: model = "3d": search each vehicle train's linear critical speed (hunting) on straight track
    critical_speed: bool = False
    #: "rigid": the bridge held rigid, the baseline of the bridge's influence (no deck response)
    bridge: Literal["flexible", "rigid"] = "flexible"


class CustomTrain(_Section):
    name: Text
    axles: Annotated[list[Annotated[tuple[AxleOffset, AxleLoad], BeforeValidator(_pair)]], Field(min_length=1)]

    @model_validator(mode="after")
    def _spacing(self):
        _check_axle_spacing([offset for offset, _ in self.axles], "axles")
        return self


def _known_train(name: str) -> str:
    known = HSLM_A_NAMES + catalogue_names() + VEHICLE_NAMES
    if name not in known:
        raise problem(f"a train of the catalogue ({', '.join(known)})", repr(name))
    return name


class TrainFile(_Section):
    name: Text
    file: Text


class Trains(_Section):
    use: Optional[list[Annotated[str, BeforeValidator(_known_train)]]] = None
    custom: list[CustomTrain] = []
    files: list[TrainFile] = []


class RuleOverride(_Section):
    """A changed limit for one rule (a national annex value, say); the reason is printed with it."""

    rule: Text
    limit: Optional[Text] = None
    limit_expression: Optional[Text] = None
    reason: Text

    @model_validator(mode="after")
    def _one_limit(self):
        if (self.limit is None) == (self.limit_expression is None):
            raise problem("exactly one of 'limit' (a quantity such as '6 m/s^2') or 'limit_expression'", "both" if self.limit else "neither")
        return self


class Rules(_Section):
    sets: Optional[list[Text]] = None
    files: list[Text] = []
    override: list[RuleOverride] = []
    #: named inputs of the rule expressions (docs/rules.md): a quantity string or a number
    inputs: dict[str, float | str] = {}

    @model_validator(mode="before")
    @classmethod
    def _input_values(cls, data):
        inputs = data.get("inputs", {}) if isinstance(data, dict) else {}
        expected = "a quantity such as '70 deg' or a number such as 0.4"
        for name, value in inputs.items() if isinstance(inputs, dict) else ():
            if not name.isidentifier():
                raise problem("a name of letters, digits and underscores, as in rule expressions (e.g. flange_angle)", repr(name), f"inputs.{name}")
            if isinstance(value, bool) or not isinstance(value, (int, float, str)):
                raise problem(expected, repr(value), f"inputs.{name}")
            try:
                # quantity_from_text guards pint against strings it would parse without bound
                number = (units.quantity_from_text(value) if isinstance(value, str) else units.ureg.Quantity(value)).magnitude
            except Exception:  # pint raises several kinds for a bad string
                raise problem(expected, repr(value), f"inputs.{name}") from None
            if not abs(number) < float("inf"):  # also refuses nan
                raise problem(f"{expected} (finite)", repr(value), f"inputs.{name}")
        return data


class Variant(_Section):
    """A named copy of the bridge with some keys changed, for `eurocheck compare`."""

    name: Text
    set: dict[str, object]


SectionModulus = _quantity(units.SECTION_MODULUS, "a section modulus", "0.0001 m^3", "1000 m^3")
ResidualStress = _quantity(units.STRESS, "a residual stress (signed)", "-500 MPa", "500 MPa", "5 MPa")


class PolishDesign(_Section):
    """Inputs of the PN limit states of seed 003 (single spans)."""

    load_class: Annotated[int, Field(ge=-2, le=4)] = 2
    gamma_f: Annotated[float, Field(ge=1.0, le=2.0)] = 1.5
    permanent_load: _quantity(units.FORCE_PER_LENGTH, "a permanent load per length", "0.1 kN/m", "10 MN/m")
    permanent_load_factor: Annotated[float, Field(ge=1.0, le=2.0)]
    section_modulus_bottom: SectionModulus
    section_modulus_top: SectionModulus
    modular_ratio: Annotated[float, Field(gt=1.0, le=30.0)]
    residual_stress_steel: ResidualStress = 0.0
    residual_stress_concrete: ResidualStress = 0.0


class BridgeInput(_Section):
    project: Project
    bridge: Bridge
    track: Track
    line: Line
    analysis: Analysis
    trains: Trains = Trains()
    pn: Optional[PolishDesign] = None
    ttbi: Optional[TTBI] = None
    rules: Rules = Rules()
    variants: list[Variant] = []
