"""The response quantities and named inputs that rule files may refer to.

Rule files declare; this module registers what each name means and how it is read from an
analysis result. A quantity the analysis did not compute raises NotComputed with the reason,
which the evaluation reports as NOT EVALUATED.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from eurocheck.analysis import AnalysisResult
from eurocheck.bridges.model import NotAvailable
from eurocheck.units import ureg


class NotComputed(Exception):
    """The analysis has no value for this quantity; the message says why."""


class Incomplete(NotComputed):
    """The analysis covers only part of what the check needs (speeds, spans, a loaded deck): the
    values it found, `records`, can show a FAIL, never a PASS; the message says what is missing."""

    def __init__(self, reason: str, records: list[Record]):
        super().__init__(reason)
        self.records = records


@dataclass(frozen=True)
class Record:
    """One value of a response quantity and the case that produced it (SI units)."""

    value: float
    train: str | None = None
    speed: float | None = None  # [m/s]
    x: float | None = None  # [m]
    #: named inputs that take another value for this record (e.g. the span of a per-span
    #: deflection), as SI magnitudes
    context: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class ResponseQuantity:
    name: str
    unit: str  # SI unit of the records
    display_unit: str
    description: str
    read: Callable[[AnalysisResult], list[Record]]


def _covered(name: str, read: Callable[[AnalysisResult], list[Record]]) -> Callable[[AnalysisResult], list[Record]]:
    """`read`, raising Incomplete with the analysis' coverage gap of quantity `name` if it has one."""

    def checked(result: AnalysisResult) -> list[Record]:
        records = read(result)
        gap = result.coverage_gaps.get(name)
        if gap:
            raise Incomplete(gap, [r for r in records if np.isfinite(r.value)])
        return records

    return checked


def _loaded(response) -> np.ndarray:
    """Per speed: the sweep holds a deck response (a TTBI speed whose every crossing left the deck unloaded does not)."""
    return response.loaded


def _sweep_records(result: AnalysisResult, attribute: str) -> list[Record]:
    records = []
    for response in result.trains:
        sweep = response.sweep
        values = getattr(sweep, attribute)
        loaded = _loaded(response)
        for i, speed in enumerate(sweep.speeds):
            if not loaded[i]:
                continue
            k = int(np.argmax(values[i]))
            records.append(Record(float(values[i, k]), response.train.name, float(speed), float(sweep.points[k])))
    return records


def _phi(name: str) -> str:
    return name.replace("Phi", "Φ")


def _lm71_records(result: AnalysisResult) -> list[Record]:
    lm71 = result.lm71
    records = []
    for case in lm71.per_span:
        what = f"α·{_phi(lm71.Phi_name)}·{case.model} (α = {case.alpha:g}, {_phi(lm71.Phi_name)} = {case.Phi:.3f})"
        if len(lm71.per_span) > 1:
            what = f"span {case.span_index + 1}: " + what
        records.append(Record(case.value, what, None, case.x, {"span": case.span}))
    return records


def _comfort_records(result: AnalysisResult) -> list[Record]:
    lm71 = result.lm71
    records = []
    for case in lm71.comfort:
        what = f"{_phi(lm71.Phi_name)}·LM71, α = 1 ({_phi(lm71.Phi_name)} = {case.Phi:.3f})"
        if len(lm71.comfort) > 1:
            what = f"span {case.span_index + 1}: " + what
        records.append(Record(case.value, what, None, case.x, {"span": case.span}))
    return records


def _end_rotation_records(result: AnalysisResult) -> list[Record]:
    case = result.lm71.end_rotation
    if case is None:
        raise NotComputed("no end rotation was computed")
    end = "start" if case.x == 0.0 else "end"
    return [Record(case.value, f"α·{_phi(result.lm71.Phi_name)}·{case.model}, deck {end}", None, case.x)]


def _twist_loading(result: AnalysisResult) -> str:
    detail = result.lm71.twist_detail
    tracks = result.case.tracks
    if result.bridge.torsion is None:
        where = "the track"
    elif len(tracks) == 1:
        where = "the track" + (f" at {tracks[0]:+g} m" if tracks[0] else "")
    else:
        where = "track(s) " + ", ".join(f"{j + 1} ({tracks[j]:+g} m)" for j in detail.loaded_tracks)
    shift = f", {1e3 * detail.centrifugal_shift:.0f} mm of it centrifugal and cant" if detail.centrifugal_shift else ""
    return f"α·{_phi(result.lm71.Phi_name)}·{result.lm71.twist.model} on {where}, {1e3 * detail.load_offset:.0f} mm off centre (r/18{shift}), over 3 m"


def _twist_records(result: AnalysisResult) -> list[Record]:
    case = result.lm71.twist
    if case is None:
        raise NotComputed(result.lm71.twist_reason)
    return [Record(case.value, _twist_loading(result), None, case.x)]


def _total_twist_records(result: AnalysisResult) -> list[Record]:
    case = result.lm71.twist
    if case is None:
        raise NotComputed(result.lm71.twist_reason)
    if result.case.existing_twist is None:
        raise NotComputed("needs the track's own twist over 3 m where the bridge carries no traffic (track.existing_twist, e.g. '1.5 mm' in a transition curve; '0 mm' for none)")
    label = f"{_twist_loading(result)} + track twist {1e3 * result.case.existing_twist:g} mm"
    return [Record(case.value + result.case.existing_twist, label, None, case.x)]


def _dead_load_records(result: AnalysisResult) -> list[Record]:
    if result.dead_load_deflection is None:
        raise NotComputed(result.dead_load_reason)
    source = "PN permanent load g_k" if result.pn is not None else "permanent actions m g (all mass per length given)"
    i = int(np.argmax(result.case.spans))
    return [Record(result.dead_load_deflection, source, None, float(result.bridge.span_starts[i] + result.case.spans[i] / 2))]


def _pn(attribute: str, label: str):
    def read(result: AnalysisResult) -> list[Record]:
        if result.pn is None:
            raise NotComputed("needs the PN inputs of seed 003 ([pn] in bridge.toml: permanent load, section moduli, modular ratio)")
        return [Record(float(getattr(result.pn, attribute)), label, None, result.case.spans[0] / 2)]

    return read


def _not_computed(reason: str) -> Callable[[AnalysisResult], list[Record]]:
    def read(result: AnalysisResult) -> list[Record]:
        raise NotComputed(reason)

    return read


#: Vertical carbody acceleration b_v of each comfort level [m/s2]: EN 1990:2002+A1:2005
#: A2.4.4.3.1, Table A2.9 (seed 002, seed 003).
COMFORT_BV = {"very good": 1.0, "good": 1.3, "acceptable": 2.0}

_NEEDS_TTBI = "needs the train-track-bridge interaction solver (analysis.method = 'ttbi')"
_NEEDS_LATERAL = "needs lateral wheel-rail forces: the vertical-plane TTBI has none; set ttbi.model = \"3d\" (two rails, wheel-rail contact with creep)"


def _safety_records(quantity: str):
    """Per train and speed, a 3D running-safety or lateral maximum (eurocheck.ttbi.safety_envelope),
    the realisation and the wheel that gave it named."""

    def read(result: AnalysisResult) -> list[Record]:
        if result.case.method != "ttbi":
            raise NotComputed(_NEEDS_TTBI)
        if result.case.ttbi.model != "3d":
            raise NotComputed(_NEEDS_LATERAL)
        if quantity == "deck_lateral_acceleration" and not result.bridge.as_modal().has_lateral:
            raise NotComputed(
                "the bridge model has no lateral shapes (a laterally rigid deck): give bridge.lateral_bending_stiffness and the torsion "
                "keys of a beam bridge, or lateral columns v_left, v_right in the modes file (docs/modal-file.md)"
            )
        records = []
        for response in result.trains:
            envelope = response.ttbi
            safety = envelope.running_safety
            if safety is None:
                raise NotComputed(f"no 3D crossing of {response.train.name} loaded the deck (the notes say why)")
            for i, speed in enumerate(response.sweep.speeds):
                value = safety.values[quantity][i]
                if np.isnan(value):  # no crossing at this speed loaded the deck
                    continue
                seed = f" (profile seed {envelope.seeds[safety.realisation[quantity][i]]})" if envelope.seeds else ""
                where = safety.where[quantity][i]
                records.append(Record(float(value), f"{response.train.name}{seed}" + (f", {where}" if where else ""), float(speed), None))
        return records

    return read


def _ttbi_records(attribute: str, realisation: str):
    def read(result: AnalysisResult) -> list[Record]:
        if result.case.method != "ttbi":
            raise NotComputed(_NEEDS_TTBI)
        records = []
        for response in result.trains:
            envelope = response.ttbi
            values = getattr(envelope, attribute)
            chosen = getattr(envelope, realisation)
            loaded = envelope.loaded
            for i, speed in enumerate(response.sweep.speeds):
                # a speed whose crossings left the deck unloaded has no value, except the unloading
                # where the wheels lost contact over the deck: 1 - Q/Q0 = 1 there
                if not loaded[i] and not (attribute == "wheel_unloading" and envelope.lift_off[i]):
                    continue
                label = response.train.name if not envelope.seeds else f"{response.train.name} (profile seed {envelope.seeds[chosen[i]]})"
                records.append(Record(float(values[i]), label, float(speed), None))
        return records

    return read

def _deck_end_records(attribute: str):
    """delta_H or delta_V per deck end (EN 1991-2 6.5.4.5.2), with the load model governing each."""

    def read(result: AnalysisResult) -> list[Record]:
        response = result.deck_ends
        if response is None:
            raise NotComputed("the deck-end displacements were not computed")
        reason = getattr(response, f"{attribute}_reason")
        if reason:
            raise NotComputed(reason)
        modal = ""
        if response.rotations_from_modes:
            modal = " (rotations from the retained modes)" if result.case.reduced_model is None else " (rotations from every mode of the reduced model)"
        return [Record(d.value, f"α·{d.model} (α = {d.alpha:g}, no Φ), {d.end.label}{modal}", None, d.end.x) for d in getattr(response, attribute)]

    return read


def _horizontal(result: AnalysisResult):
    response = result.horizontal
    if response is None:
        raise NotComputed("the horizontal deformation was not computed")
    if response.reason:
        raise NotComputed(response.reason)
    return response


def _angle_change_records(result: AnalysisResult) -> list[Record]:
    response = _horizontal(result)
    return [Record(e.angle.value, f"{response.loads_text()}, {e.end.label}", None, e.end.x) for e in response.ends]


def _curvature_radius_records(result: AnalysisResult) -> list[Record]:
    response = _horizontal(result)
    records = []
    for s in response.spans:
        label = f"span {s.span_index + 1}: r = L²/(8 δ_h), δ_h = {1e3 * s.deflection.value:.3g} mm under {response.loads_text(s.span_index)}"
        records.append(Record(s.radius, label, None, s.x, {"span": s.span}))
    return records


def _modal_lateral_reason(case) -> str:
    """Why a modal bridge has no first lateral frequency, and what would give it one."""
    name = case.modal.path.name if case.modal is not None else "the modes file"
    if case.reduced_model is not None:
        return f"no mode of the reduced model {name} is dominantly lateral: give bridge.lateral_frequency"
    if case.modal is not None and case.modal.lateral_rails is not None:
        return f"no mode of {name} is dominantly lateral: export the lateral modes with it, or give bridge.lateral_frequency"
    return (
        f"the first lateral frequency is unknown: {name} holds no lateral shapes; add columns v_left, v_right (and v) "
        "with its lateral modes, name a Craig-Bampton model (bridge.reduced_model) instead, or give bridge.lateral_frequency"
    )


def _lateral_frequency_records(result: AnalysisResult) -> list[Record]:
    frequency = result.bridge.first_lateral_frequency
    if frequency is None:
        if result.case.bridge_type == "modal":
            raise NotComputed(_modal_lateral_reason(result.case))
        raise NotComputed("needs bridge.lateral_bending_stiffness (EI about the vertical axis): the beam model has no lateral bending")
    return [Record(float(frequency), "first lateral bending mode", None, None)]


def _safety_quantities() -> tuple[ResponseQuantity, ...]:
    """The 3D TTBI's running-safety and lateral quantities (ttbi.model = "3d"), maxima while the wheels
    (pivots) are on the deck; forces 20 Hz 4th-order Butterworth low-passed (eurocheck.ttbi.outcome3d)."""
    rows = (
        ("nadal_index", "nadal", "", "", "largest Y/Q per wheel, 20 Hz low-pass (EN 14363), 3D TTBI"),
        ("guiding_force_sum", "guiding_force_sum", "N", "kN", "largest |sum of guiding forces| of a wheelset, 2 m sliding mean (Prud'homme, EN 14363), 3D TTBI"),
        ("guiding_force_rms", "instability_rms", "N", "kN", "largest 100 m sliding rms of a wheelset's sum of guiding forces, band-passed f0 +- 2 Hz (EN 14363 instability [verify]), 3D TTBI"),
        ("overturning_coefficient", "overturning", "", "", "overturning coefficient C_ovt = |Q_l - Q_r| / (Q_l + Q_r) of a wheelset (Messina study [verify]), 3D TTBI"),
        ("derailment_coefficient", "derailment", "", "", "derailment coefficient C_d = Y/Q per wheel (Messina study [verify]), 3D TTBI"),
        ("carbody_acceleration_y", "carbody_lateral_acceleration", "m/s^2", "m/s^2", "largest lateral carbody acceleration above a bogie over the deck, 0.4-4 Hz band-pass [assumed], 3D TTBI"),
        ("deck_acceleration_y", "deck_lateral_acceleration", "m/s^2", "m/s^2", "largest lateral deck acceleration at the output points (mean of the rails), 3D TTBI"),
        ("wheelset_lateral_offset", "wheelset_lateral_offset", "m", "mm", "largest lateral offset of a wheelset from the track centre over the deck, 3D TTBI"),
    )
    return tuple(ResponseQuantity(name, unit, shown, text, _covered(name, _safety_records(field))) for name, field, unit, shown, text in rows)


QUANTITIES: dict[str, ResponseQuantity] = {
    q.name: q
    for q in (
        ResponseQuantity(
            "deck_acceleration_z",
            "m/s^2",
            "m/s^2",
            "peak vertical deck acceleration at the output points, every train and speed (moving-load or TTBI analysis)",
            _covered("deck_acceleration_z", lambda r: _sweep_records(r, "acceleration_max")),
        ),
        ResponseQuantity(
            "deck_displacement_z",
            "m",
            "mm",
            "peak vertical deck displacement at the output points, every train and speed (moving-load or TTBI analysis)",
            _covered("deck_displacement_z", lambda r: _sweep_records(r, "displacement_max")),
        ),
        ResponseQuantity(
            "deflection_lm71_z",
            "m",
            "mm",
            "largest static vertical deflection under alpha x Phi x LM71",
            _lm71_records,
        ),
        ResponseQuantity(
            "deflection_comfort_z",
            "m",
            "mm",
            "largest static vertical deflection under Phi x LM71 with alpha = 1, per span (EN 1990 A2.4.4.3.2(5) [verify])",
            _comfort_records,
        ),
        ResponseQuantity("deck_end_rotation", "rad", "mrad", "largest rotation of a deck end under alpha x Phi x LM71 (and SW)", _end_rotation_records),
        ResponseQuantity(
            "deck_twist",
            "m",
            "mm",
            "largest deck twist over 3 m between the rails (gauge 1.435 m) under alpha x Phi x LM71 (and SW), loads r/18 off their track's centre (and shifted by centrifugal force and cant), bases straddling the deck ends",
            _twist_records,
        ),
        ResponseQuantity("total_twist", "m", "mm", "deck twist plus the track's own twist over 3 m (track.existing_twist)", _total_twist_records),
        ResponseQuantity(
            "deflection_dead_load_z",
            "m",
            "mm",
            "midspan deflection of the longest span under the permanent actions (PN g_k, else m g)",
            _dead_load_records,
        ),
        ResponseQuantity("deflection_pn_live_load_z", "m", "mm", "w(M_usk): deflection under the PN characteristic live load alpha_k x LM71", _pn("w_usk", "α_k·LM71 at midspan")),
        ResponseQuantity("deflection_pn_live_load_dynamic_z", "m", "mm", "w(M_uk): the same with the PN dynamic coefficient phi", _pn("w_uk", "φ·α_k·LM71 at midspan")),
        ResponseQuantity("stress_steel_uls", "Pa", "MPa", "PN design stress sigma_ao in the steel bottom fibres under M_o", _pn("sigma_ao", "M_o = γ_g M_gk + γ_f M_uk")),
        ResponseQuantity("stress_concrete_uls", "Pa", "MPa", "PN design stress sigma_bo in the concrete slab under M_o", _pn("sigma_bo", "M_o = γ_g M_gk + γ_f M_uk")),
        ResponseQuantity("stress_steel_fatigue", "Pa", "MPa", "PN characteristic stress sigma_ak in the steel bottom fibres under M_uk + M_gk", _pn("sigma_ak", "M_uk + M_gk")),
        ResponseQuantity("stress_concrete_fatigue", "Pa", "MPa", "PN characteristic stress sigma_bk in the concrete slab under M_uk + M_gk", _pn("sigma_bk", "M_uk + M_gk")),
        ResponseQuantity(
            "wheel_unloading",
            "",
            "",
            "largest wheel unloading 1 - Q/Q0 while the wheel is on the deck, 20 Hz 4th-order Butterworth low-pass (EN 14363, D5.1), TTBI",
            _covered("wheel_unloading", _ttbi_records("wheel_unloading", "unloading_realisation")),
        ),
        ResponseQuantity(
            "carbody_acceleration",
            "m/s^2",
            "m/s^2",
            "largest vertical carbody acceleration above a bogie while it is over the deck, 0.4-4 Hz band-pass (D5.1), TTBI",
            _covered("carbody_acceleration", _ttbi_records("carbody_acceleration", "carbody_realisation")),
        ),
        *_safety_quantities(),
        ResponseQuantity(
            "rail_slope",
            "",
            "%",
            "largest slope of the rail axis under service loads and temperature",
            _not_computed("needs the static service-load and temperature combinations of long-span bridges, not in this version"),
        ),
        ResponseQuantity(
            "deck_end_displacement_x",
            "m",
            "mm",
            "delta_H: longitudinal displacement of the deck top at every deck end from its end rotation under alpha x LM71 (SW/0 on continuous decks), no Phi; at a joint between decks the sum of both ends (EN 1991-2 6.5.4.5.2)",
            _deck_end_records("horizontal"),
        ),
        ResponseQuantity(
            "deck_end_displacement_z",
            "m",
            "mm",
            "delta_V: uplift of the deck beyond its end bearing from the end rotation under alpha x LM71 (SW/0 on continuous decks), no Phi, relative to the abutment or the adjacent deck (EN 1991-2 6.5.4.5.2)",
            _deck_end_records("vertical"),
        ),
        ResponseQuantity(
            "horizontal_angle_change",
            "rad",
            "mrad",
            "rotation in plan of every deck end (at a joint between decks the sum of both) under nosing, centrifugal force and the wind given (EN 1990 A2.4.4.2.4)",
            _angle_change_records,
        ),
        ResponseQuantity(
            "horizontal_curvature_radius",
            "m",
            "m",
            "radius of curvature r = L^2 / (8 delta_h) of every span bent laterally by nosing, centrifugal force and the wind given (EN 1990 A2.4.4.2.4)",
            _curvature_radius_records,
        ),
        ResponseQuantity("lateral_frequency_first", "Hz", "Hz", "first natural frequency of lateral vibration of the deck (EN 1990 A2.4.4.2.4(3))", _lateral_frequency_records),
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
        NamedInput("span", "m", "span length L (for per-span quantities the record's own span; else the longest span)", lambda r: r.case.span),
        NamedInput("span_count", "", "number of spans", lambda r: len(r.case.spans)),
        NamedInput("n0", "Hz", "first natural bending frequency", lambda r: r.n0),
        NamedInput("n3", "Hz", "third natural bending frequency (unknown for modal files with fewer than 3 vertical bending modes)", lambda r: _known(r.n3, "the modes file has fewer than three vertical bending modes (lateral and torsion modes left out)")),
        NamedInput("max_mode_frequency", "Hz", "highest frequency among the retained modes", lambda r: r.max_mode_frequency),
        NamedInput("first_omitted_mode_frequency", "Hz", "frequency of the lowest mode left out of the analysis", lambda r: r.first_omitted_mode_frequency),
        NamedInput("comfort_span_factor", "", "EN 1990 A2.4.4.3.2(5) factor on L/delta: 0.7 for 1-2 spans, 0.9 continuous >= 3 spans, 1.0 simple spans >= 3 [public]", lambda r: _comfort_span_factor(r)),
        NamedInput("line_speed", "m/s", "maximum line speed at the site", lambda r: r.case.max_speed),
        NamedInput("speed_max", "m/s", "highest speed analysed", lambda r: r.case.speed_max),
        NamedInput("classification_factor", "", "classification factor alpha", lambda r: r.case.classification_factor),
        NamedInput("track_type", None, "'ballasted' or 'ballastless'", lambda r: r.case.track_type),
        NamedInput("material", None, "bridge material (Table 6.6 row)", lambda r: r.case.material),
        NamedInput("bridge_type", None, "'simply_supported', 'continuous' or 'modal'", lambda r: r.case.bridge_type),
        NamedInput("track_maintenance", None, "'standard' or 'careful'", lambda r: r.case.maintenance),
        NamedInput("analysis_method", None, "'moving_load' or 'ttbi'", lambda r: r.case.method),
        NamedInput("comfort_bv", "m/s^2", "b_v of line.comfort_level: 1.0, 1.3 or 2.0 m/s2 (EN 1990 A2.4.4.3.1)", lambda r: COMFORT_BV[r.case.comfort_level]),
        NamedInput("deck_arrangement", None, "'single deck', or 'multi-deck' for a series of simply supported spans (EN 1990 Table A2.8)", lambda r: _deck_arrangement(r)),
        NamedInput("track_bridge_response", None, "'combined' or 'neglected': track.combined_track_bridge_response (EN 1991-2 6.5.4.5.2)", lambda r: "combined" if r.case.combined_track_bridge_response else "neglected"),
    )
}


def _known(value, reason: str):
    if value is None:
        raise NotAvailable(reason)
    return value


def _deck_arrangement(result: AnalysisResult) -> str:
    """Several decks one after the other (a series of simply supported spans) are a multi-deck
    bridge in EN 1990 Table A2.8; a single span or a continuous girder is a single deck."""
    separate = len(result.case.spans) > 1 and result.case.bridge_type == "continuous" and result.case.continuity == "simply_supported_spans"
    return "multi-deck" if separate else "single deck"


def _comfort_span_factor(result: AnalysisResult) -> float:
    n = len(result.case.spans)
    if n <= 2:
        return 0.7
    return 0.9 if result.case.continuity == "continuous" else 1.0


class Unknown:
    """A named input the analysis could not give; using it makes a rule NOT EVALUATED."""

    def __init__(self, reason: str):
        self.reason = reason


def variables_for(result: AnalysisResult) -> dict[str, object]:
    """Every named input as a pint quantity (numbers), a string (text values), or Unknown."""
    out = {}
    for v in NAMED_INPUTS.values():
        try:
            value = v.read(result)
        except NotAvailable as exc:
            out[v.name] = Unknown(str(exc))
            continue
        out[v.name] = value if v.unit is None else ureg.Quantity(value, v.unit)
    return out


def probe_variables() -> dict[str, object]:
    """Unit-valued stand-ins for every named input, to check a rule's dimensions at load time."""
    return {v.name: ("ballasted" if v.unit is None else ureg.Quantity(1.0, v.unit)) for v in NAMED_INPUTS.values()}

