"""The bridge.toml schema: every key, its kind, its default and where the default comes from.

Quantities are written as strings with units ("20 m", "15 t/m") and held in SI floats after
validation. Defaults that stand for an engineering choice are recorded by `loader` so that the
report and the terminal can say which values the user did not give.
"""

from __future__ import annotations

from typing import Annotated, Literal, Optional

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from eurocheck import units
from eurocheck.codes.en1991_2 import MATERIALS
from eurocheck.trains.hslm import HSLM_A_NAMES


def problem(expected: str, found: str) -> PydanticCustomError:
    """A validation error that carries the 'expected' and 'found' parts of the message."""
    return PydanticCustomError("eurocheck", "{found}", {"expected": expected, "found": found})


def _quantity(kind: units.Kind, allow_zero: bool = False, below: tuple[float, str] | None = None):
    """A field given as a quantity string of `kind`, held as its SI magnitude (positive)."""

    def parse(value: object) -> float:
        try:
            number = units.parse_quantity(value, kind)
        except units.QuantityError as exc:
            raise problem(f"{kind.name} such as '{kind.example}'", str(exc)) from None
        if number < 0 or (number == 0 and not allow_zero):
            sign = "zero or positive" if allow_zero else "positive"
            raise problem(f"a {sign} value ({kind.name}, e.g. '{kind.example}')", repr(value))
        if below is not None and number >= below[0]:
            shown = f"{100 * number:.4g} %" if kind is units.RATIO else f"{number:.4g} {kind.si_unit}"
            raise problem(f"{kind.name} below {below[1]} (e.g. '{kind.example}')", f"{value!r} (= {shown})")
        return number

    return Annotated[float, BeforeValidator(parse), Field(json_schema_extra={"kind": kind.name, "example": kind.example})]


Length = _quantity(units.LENGTH)
OffsetLength = _quantity(units.LENGTH, allow_zero=True)
MassPerLength = _quantity(units.MASS_PER_LENGTH)
BendingStiffness = _quantity(units.BENDING_STIFFNESS)
Frequency = _quantity(units.FREQUENCY)
Speed = _quantity(units.SPEED)
Force = _quantity(units.FORCE)
#: Damping ratios above 20 % are far outside bridge practice: almost surely '1' meant '1 %'.
DampingRatio = _quantity(units.RATIO, allow_zero=True, below=(0.2, "20 %"))


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Project(_Section):
    name: str
    reference: str = ""
    engineer: str = ""
    client: str = ""


class Bridge(_Section):
    type: Literal["simply_supported"]
    span: Length
    mass_per_length: MassPerLength
    bending_stiffness: Optional[BendingStiffness] = None
    natural_frequency: Optional[Frequency] = None
    material: Literal[MATERIALS]  # type: ignore[valid-type]
    damping: Optional[DampingRatio] = None

    @model_validator(mode="after")
    def _one_stiffness(self):
        given = [k for k in ("bending_stiffness", "natural_frequency") if getattr(self, k) is not None]
        if len(given) != 1:
            raise problem("exactly one of 'bending_stiffness' or 'natural_frequency'", "both" if given else "neither")
        return self


class Track(_Section):
    type: Literal["ballasted", "ballastless"]
    maintenance: Literal["standard", "careful"] = "standard"


class Line(_Section):
    max_speed: Speed
    classification_factor: Annotated[float, Field(gt=0.0, le=2.0)] = 1.0


class Analysis(_Section):
    method: Literal["moving_load"]
    speed_min: Optional[Speed] = None
    speed_max: Optional[Speed] = None
    speed_step: Optional[Speed] = None
    resonance_refinement: bool = True
    modes: Optional[Annotated[int, Field(ge=1, le=200)]] = None
    output_points: Optional[list[OffsetLength]] = None


class CustomTrain(_Section):
    name: Annotated[str, Field(min_length=1)]
    axles: Annotated[list[tuple[OffsetLength, Force]], Field(min_length=1)]


def _known_train(name: str) -> str:
    if name not in HSLM_A_NAMES:
        raise problem(f"a train of the catalogue ({', '.join(HSLM_A_NAMES)})", repr(name))
    return name


class Trains(_Section):
    use: Optional[list[Annotated[str, BeforeValidator(_known_train)]]] = None
    custom: list[CustomTrain] = []


class RuleOverride(_Section):
    """A changed limit for one rule (a national annex value, say); the reason is printed with it."""

    rule: Annotated[str, Field(min_length=1)]
    limit: Optional[str] = None
    limit_expression: Optional[str] = None
    reason: Annotated[str, Field(min_length=1)]

    @model_validator(mode="after")
    def _one_limit(self):
        if (self.limit is None) == (self.limit_expression is None):
            raise problem("exactly one of 'limit' (a quantity such as '6 m/s^2') or 'limit_expression'", "both" if self.limit else "neither")
        return self


class Rules(_Section):
    sets: Optional[list[Annotated[str, Field(min_length=1)]]] = None
    files: list[Annotated[str, Field(min_length=1)]] = []
    override: list[RuleOverride] = []


class Variant(_Section):
    """A named copy of the bridge with some keys changed, for `eurocheck compare`."""

    name: Annotated[str, Field(min_length=1)]
    set: dict[str, object]


class BridgeInput(_Section):
    project: Project
    bridge: Bridge
    track: Track
    line: Line
    analysis: Analysis
    trains: Trains = Trains()
    rules: Rules = Rules()
    variants: list[Variant] = []
