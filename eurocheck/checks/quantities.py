"""The response quantities and named inputs that rule files may refer to.

Rule files declare; this module registers what each name means and how it is read from an
analysis result. A quantity the analysis did not compute raises NotComputed with the reason,
which the evaluation reports as NOT EVALUATED.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from eurocheck.analysis import AnalysisResult
from eurocheck.bridges.simply_supported import dead_load_deflection
from eurocheck.units import ureg


class NotComputed(Exception):
    """The analysis has no value for this quantity; the message says why."""


@dataclass(frozen=True)
class Record:
    """One value of a response quantity and the case that produced it (SI units)."""

    value: float
    train: str | None = None
    speed: float | None = None  # [m/s]
    x: float | None = None  # [m]


@dataclass(frozen=True)
class ResponseQuantity:
    name: str
    unit: str  # SI unit of the records
    display_unit: str
    description: str
    read: Callable[[AnalysisResult], list[Record]]


def _sweep_records(result: AnalysisResult, attribute: str) -> list[Record]:
    records = []
    for response in result.trains:
        sweep = response.sweep
        values = getattr(sweep, attribute)
        for i, speed in enumerate(sweep.speeds):
            k = int(np.argmax(values[i]))
            records.append(Record(float(values[i, k]), response.train.name, float(speed), float(sweep.points[k])))
    return records


def _lm71_records(result: AnalysisResult) -> list[Record]:
    lm71 = result.lm71
    return [Record(lm71.deflection, f"α·{lm71.Phi_name.replace('Phi', 'Φ')}·LM71 (α = {lm71.alpha:g}, {lm71.Phi_name.replace('Phi', 'Φ')} = {lm71.Phi:.3f})", None, lm71.basic.x)]


def _dead_load_records(result: AnalysisResult) -> list[Record]:
    beam = result.beam
    w = dead_load_deflection(beam.span, beam.mass_per_length, beam.bending_stiffness)
    return [Record(w, "permanent actions (m g)", None, beam.span / 2)]


def _not_computed(reason: str) -> Callable[[AnalysisResult], list[Record]]:
    def read(result: AnalysisResult) -> list[Record]:
        raise NotComputed(reason)

    return read


_NEEDS_TTBI = "needs the train-track-bridge interaction solver (analysis.method = 'ttbi'), not in this version"
_NEEDS_PN = "needs the PN-85/S-10030 load model and section data, not in this version"

QUANTITIES: dict[str, ResponseQuantity] = {
    q.name: q
    for q in (
        ResponseQuantity(
            "deck_acceleration_z",
            "m/s^2",
            "m/s^2",
            "peak vertical deck acceleration, moving-load analysis, every train and speed at the output points",
            lambda r: _sweep_records(r, "acceleration_max"),
        ),
        ResponseQuantity(
            "deck_displacement_z",
            "m",
            "mm",
            "peak vertical deck displacement, moving-load analysis, every train and speed at the output points",
            lambda r: _sweep_records(r, "displacement_max"),
        ),
        ResponseQuantity(
            "deflection_lm71_z",
            "m",
            "mm",
            "largest static vertical deflection under alpha x Phi x LM71",
            _lm71_records,
        ),
        ResponseQuantity(
            "deflection_dead_load_z",
            "m",
            "mm",
            "midspan deflection under the permanent actions m g (all mass per length given)",
            _dead_load_records,
        ),
        ResponseQuantity("deflection_pn_live_load_z", "m", "mm", "deflection under the PN characteristic live load", _not_computed(_NEEDS_PN)),
        ResponseQuantity("stress_steel_uls", "Pa", "MPa", "PN design stress in the steel bottom fibres", _not_computed(_NEEDS_PN)),
        ResponseQuantity("stress_concrete_uls", "Pa", "MPa", "PN design stress in the concrete top fibres", _not_computed(_NEEDS_PN)),
        ResponseQuantity("stress_steel_fatigue", "Pa", "MPa", "PN characteristic stress in the steel bottom fibres", _not_computed(_NEEDS_PN)),
        ResponseQuantity("stress_concrete_fatigue", "Pa", "MPa", "PN characteristic stress in the concrete top fibres", _not_computed(_NEEDS_PN)),
        ResponseQuantity("wheel_unloading", "", "", "largest wheel unloading 1 - Q/Q0, 20 Hz low-pass (EN 14363)", _not_computed(_NEEDS_TTBI)),
        ResponseQuantity("nadal_index", "", "", "largest Y/Q per wheel, 20 Hz low-pass (EN 14363)", _not_computed(_NEEDS_TTBI)),
        ResponseQuantity("guiding_force_sum", "N", "kN", "sum of guiding forces, 2 m sliding mean (Prud'homme)", _not_computed(_NEEDS_TTBI)),
        ResponseQuantity("overturning_coefficient", "", "", "overturning coefficient C_ovt (Messina study)", _not_computed(_NEEDS_TTBI)),
        ResponseQuantity("derailment_coefficient", "", "", "derailment coefficient C_d (Messina study)", _not_computed(_NEEDS_TTBI)),
        ResponseQuantity(
            "rail_slope",
            "",
            "%",
            "largest slope of the rail axis under service loads and temperature",
            _not_computed("needs the static service-load and temperature combinations of long-span bridges, not in this version"),
        ),
    )
}


@dataclass(frozen=True)
class NamedInput:
    name: str
    unit: str | None  # None for text values
    description: str
    read: Callable[[AnalysisResult], object]


NAMED_INPUTS: dict[str, NamedInput] = {
    v.name: v
    for v in (
        NamedInput("span", "m", "span length L", lambda r: r.case.span),
        NamedInput("n0", "Hz", "first natural bending frequency", lambda r: r.n0),
        NamedInput("n3", "Hz", "third natural bending frequency", lambda r: r.n3),
        NamedInput("max_mode_frequency", "Hz", "highest frequency among the retained modes", lambda r: r.max_mode_frequency),
        NamedInput("first_omitted_mode_frequency", "Hz", "frequency of the lowest mode left out of the analysis", lambda r: r.first_omitted_mode_frequency),
        NamedInput("line_speed", "m/s", "maximum line speed at the site", lambda r: r.case.max_speed),
        NamedInput("speed_max", "m/s", "highest speed analysed", lambda r: r.case.speed_max),
        NamedInput("classification_factor", "", "classification factor alpha", lambda r: r.case.classification_factor),
        NamedInput("track_type", None, "'ballasted' or 'ballastless'", lambda r: r.case.track_type),
        NamedInput("material", None, "bridge material (Table 6.6 row)", lambda r: r.case.material),
        NamedInput("bridge_type", None, "'simply_supported'", lambda r: "simply_supported"),
        NamedInput("track_maintenance", None, "'standard' or 'careful'", lambda r: r.case.maintenance),
    )
}


def variables_for(result: AnalysisResult) -> dict[str, object]:
    """Every named input as a pint quantity (numbers) or a string (text values)."""
    out = {}
    for v in NAMED_INPUTS.values():
        value = v.read(result)
        out[v.name] = value if v.unit is None else ureg.Quantity(value, v.unit)
    return out


def probe_variables() -> dict[str, object]:
    """Unit-valued stand-ins for every named input, to check a rule's dimensions at load time."""
    return {v.name: ("ballasted" if v.unit is None else ureg.Quantity(1.0, v.unit)) for v in NAMED_INPUTS.values()}
