"""Flat, already formatted data for the report template and the terminal table."""

from __future__ import annotations

import datetime as dt
import os

import numpy as np

from eurocheck import __version__
from eurocheck.analysis import AnalysisResult
from eurocheck.checks.evaluate import NOT_APPLICABLE, CheckResult, verdict
from eurocheck.checks.quantities import QUANTITIES, Record
from eurocheck.checks.rules import RuleSet
from eurocheck.codes import en1991_2
from eurocheck.solver.moving_load import SAMPLES_PER_PERIOD
from eurocheck.trains.hslm import HSLM_A_TABLE
from eurocheck.units import format_quantity, ureg

CONFIDENCE_TEXT = {
    "seed": "quoted by a source paper",
    "public": "quoted by public documents",
    "verify": "value still to be verified against the standard",
}


def report_date() -> str:
    """Today, or the SOURCE_DATE_EPOCH date for byte-reproducible reports."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = dt.datetime.fromtimestamp(int(epoch), dt.timezone.utc) if epoch else dt.datetime.now(dt.timezone.utc)
    return when.strftime("%Y-%m-%d")


def kmh(speed: float) -> str:
    return f"{speed * 3.6:.0f} km/h" if abs(speed * 3.6 - round(speed * 3.6)) < 1e-6 else f"{speed * 3.6:.1f} km/h"


def governing_text(record: Record | None) -> str:
    if record is None:
        return ""
    text = record.train or ""
    if record.speed is not None:
        text += f" at {kmh(record.speed)}"
    if record.x is not None:
        text += f", x = {record.x:.2f} m"
    return text


def _number(value: float | None, digits: int = 3) -> str:
    if value is None:
        return "—"
    return format_quantity(value, "", digits).strip()


def check_rows(checks: list[CheckResult]) -> list[dict]:
    """One row per applicable rule, in rule-file order."""
    rows = []
    for c in checks:
        if c.status == NOT_APPLICABLE:
            continue
        unit = f"{ureg.Unit(c.unit):~P}" if c.unit else ""
        rows.append(
            {
                "id": c.rule.id,
                "standard": c.rule.standard,
                "clause": c.rule.clause,
                "title": c.rule.title,
                "value": f"{_number(c.value)} {unit}".strip() if c.value is not None else "—",
                "limit": f"{_number(c.limit)} {unit}".strip() if c.limit is not None else "—",
                "limit_text": c.rule.limit_text if c.rule.limit_is_expression else "",
                "utilisation": f"{c.utilisation:.2f}" if c.utilisation is not None else "—",
                "status": c.status,
                "status_class": c.status.lower().replace(" ", "-"),
                "governing": governing_text(c.governing),
                "reason": c.reason,
                "confidence": c.rule.confidence,
                "confidence_text": CONFIDENCE_TEXT[c.rule.confidence],
                "source": c.rule.source,
                "note": c.rule.note,
                "quantity": QUANTITIES[c.rule.quantity].description,
                "ruleset": c.rule.ruleset,
                "origin": c.rule.origin,
                "override": c.rule.override,
            }
        )
    return rows


def not_applicable_rows(checks: list[CheckResult]) -> list[dict]:
    return [{"id": c.rule.id, "clause": c.rule.clause, "title": c.rule.title, "reason": c.reason} for c in checks if c.status == NOT_APPLICABLE]


def _train_rows(result: AnalysisResult) -> list[dict]:
    rows = []
    for r in result.trains:
        s = r.sweep
        acc = s.acceleration_max.max(axis=1)
        dis = s.displacement_max.max(axis=1)
        ia, idd = int(np.argmax(acc)), int(np.argmax(dis))
        rows.append(
            {
                "train": r.train.name,
                "axles": r.train.axle_count,
                "length": f"{r.train.length:.3f} m",
                "load": format_quantity(r.train.total_load / 1e3, "kN", 5),
                "source": r.train.source,
                "acc_max": format_quantity(acc[ia], "m/s^2", 3),
                "acc_speed": kmh(s.speeds[ia]),
                "dis_max": format_quantity(dis[idd] * 1e3, "mm", 3),
                "dis_speed": kmh(s.speeds[idd]),
                "static": format_quantity(r.static_displacement.max() * 1e3, "mm", 3),
                "phi_dyn": f"{r.phi_dyn:.3f}",
                "phi_dyn_speed": kmh(r.phi_dyn_speed),
                "static_exact": format_quantity(r.static_deflection_exact * 1e3, "mm", 3),
                "design_factor": f"{result.design_factor(r):.3f}",
                "design_deflection": format_quantity(result.design_factor(r) * r.static_deflection_exact * 1e3, "mm", 3),
                "design_deflection_value": result.design_factor(r) * r.static_deflection_exact,
                "resonance": ", ".join(f"{v * 3.6:.0f}" for v in _resonance_speeds(result, r.train) if result.case.speed_min <= v <= result.case.speed_max * 1.0000001),
            }
        )
    return rows


def _design_effect(result: AnalysisResult) -> dict:
    """EN 1991-2 6.4.6.5(3) in deflection terms: (1 + phi'_dyn + phi''/2) x train against Phi x LM71."""
    rows = _train_rows(result)
    worst = max(rows, key=lambda r: r["design_deflection_value"])
    lm71 = result.lm71.deflection
    governs = "the dynamic analysis (" + worst["train"] + ")" if worst["design_deflection_value"] > lm71 else f"α·{result.lm71.Phi_name.replace('Phi', 'Φ')}·LM71"
    return {
        "phi_double_prime": f"{result.phi_double_prime:.4f}",
        "lm71": format_quantity(lm71 * 1e3, "mm", 3),
        "worst_train": worst["train"],
        "worst": worst["design_deflection"],
        "governs": governs,
    }


def _resonance_speeds(result: AnalysisResult, train) -> list[float]:
    """v = n0 D / i, i = 1 ... 5, for the coach length D of an HSLM-A train [m/s]; none for others,
    whose regular spacing is not defined here."""
    if train.name not in HSLM_A_TABLE:
        return []
    D = HSLM_A_TABLE[train.name][1]
    return [result.n0 * D / i for i in range(1, 6)]


def _mode_rows(result: AnalysisResult) -> list[dict]:
    return [
        {"j": int(j), "frequency": f"{f:.3f} Hz", "damping": f"{100 * z:.3f} %", "modal_mass": format_quantity(m / 1e3, "t", 4)}
        for j, f, z, m in zip(result.beam.mode_numbers, result.beam.frequencies, result.beam.damping_ratios, result.beam.modal_masses)
    ]


def _figures(result: AnalysisResult, checks: list[CheckResult]) -> dict[str, str]:
    from eurocheck.report import plots  # matplotlib only when a report is drawn

    acc_limits = [c for c in checks if c.rule.quantity == "deck_acceleration_z" and c.status != NOT_APPLICABLE and c.limit is not None]
    acc_limit = acc_limits[0] if acc_limits else None
    curves_a, curves_d = [], []
    for r in result.trains:
        s = r.sweep
        curves_a.append((r.train.name, s.speeds * 3.6, s.acceleration_max.max(axis=1)))
        curves_d.append((r.train.name, s.speeds * 3.6, s.displacement_max.max(axis=1) * 1e3))
    gov_a = acc_limit.governing if acc_limit is not None and acc_limit.governing is not None else None
    figures = {
        "acceleration_envelope": plots.envelope_figure(
            curves_a,
            "Max. deck acceleration [m/s²]",
            limit=acc_limit.limit if acc_limit else None,
            limit_label=f"limit {acc_limit.limit:g} m/s² ({acc_limit.rule.clause})" if acc_limit else "",
            governing=(gov_a.speed * 3.6, gov_a.value) if gov_a is not None else None,
        ),
        "displacement_envelope": plots.envelope_figure(curves_d, "Max. deck displacement [mm]"),
    }
    for key, label, scale, unit, limit in (
        ("deck_acceleration_z", "Deck acceleration [m/s²]", 1.0, "m/s²", acc_limit.limit if acc_limit else None),
        ("deck_displacement_z", "Deck displacement [mm]", 1e3, "mm", None),
    ):
        h = result.histories.get(key)
        if h is None:
            continue
        column = int(np.argmax(np.abs(h.acceleration if key == "deck_acceleration_z" else h.displacement).max(axis=0)))
        values = (h.acceleration if key == "deck_acceleration_z" else h.displacement)[:, column] * scale
        figures[key + "_history"] = plots.history_figure(
            h.time, values, label, f"{h.train} at {kmh(h.speed)}, x = {h.points[column]:.2f} m (sampled, exact at the samples)", h.last_axle_exit, limit
        )
    return figures


def build(result: AnalysisResult, checks: list[CheckResult], rule_sets: list[RuleSet]) -> dict:
    """Everything the report shows, as strings, lists and dicts of strings."""
    case = result.case
    overall = verdict(checks)
    speeds = case.speeds()
    lm71 = result.lm71
    L = case.span
    window = ""
    if 4.0 <= L <= 100.0:
        lo, hi = en1991_2.n0_lower_limit(L), en1991_2.n0_upper_limit(L)
        inside = lo <= result.n0 <= hi
        window = (
            f"n0 = {result.n0:.2f} Hz lies {'inside' if inside else 'outside'} the limits of EN 1991-2 Figure 6.10 for L = {L:g} m "
            f"({lo:.2f} Hz to {hi:.2f} Hz). The dynamic analysis is run whatever the outcome; the EN 1991-2 Figure 6.9 "
            "flowchart is not evaluated by this version."
        )
    return {
        "title": "Design verification report: dynamic behaviour of a railway bridge",
        "project": {
            "name": case.project.name,
            "reference": case.project.reference,
            "engineer": case.project.engineer,
            "client": case.project.client,
        },
        "bridge_line": f"Simply supported span L = {L:g} m, {case.material.replace('_', ' ')}, {case.track_type} track, line speed {kmh(case.max_speed)}",
        "date": report_date(),
        "version": __version__,
        "input_file": case.path.name,
        "input_sha256": case.sha256,
        "verdict": overall,
        "verdict_class": overall.lower().replace(" ", "-"),
        "checks": check_rows(checks),
        "not_applicable": not_applicable_rows(checks),
        "rule_sets": [{"id": rs.id, "title": rs.title, "standard": rs.standard, "file": os.path.basename(rs.file)} for rs in rule_sets],
        "inputs": [{"key": s.key, "text": s.text, "origin": s.origin, "note": s.note} for s in case.settings],
        "defaults": [{"key": s.key, "text": s.text, "note": s.note} for s in case.defaults_applied],
        "method": {
            "model": (
                f"Uniform Euler-Bernoulli beam, simply supported, L = {L:g} m, m = {case.mass_per_length / 1e3:.3f} t/m, "
                f"EI = {result.beam.bending_stiffness / 1e9:.3f} GN·m². Modes sin(jπx/L), modal mass mL/2."
            ),
            "solver": (
                "Moving constant axle loads, modal superposition. Each modal equation is solved in closed form: every axle adds a "
                "forced harmonic and a free vibration that starts it from rest, both summed exactly on a uniform time grid "
                f"(step {1e3 * result.trains[0].sweep.time_step:.3f} ms, {SAMPLES_PER_PERIOD} samples per period of the highest frequency); the "
                "maxima between samples are located by exact evaluation of the same closed form. The free vibration after the "
                "last axle leaves is followed until it can no longer exceed the maximum found."
            ),
            "modes": _mode_rows(result),
            "modes_text": (
                f"{result.beam.mode_numbers.size} mode(s), up to {result.max_mode_frequency:.2f} Hz (next mode "
                f"{result.first_omitted_mode_frequency:.2f} Hz). EN 1990 A2.4.4.2.1(4)P asks for every mode up to "
                f"max(30 Hz, 1.5 n0, n3) = {result.frequency_limit:.2f} Hz."
            ),
            "damping": f"ζ = {100 * result.damping.ratio:.3f} % for every mode: {result.damping.source}.",
            "speeds": (
                f"{kmh(speeds[0])} to {kmh(speeds[-1])} in steps of {kmh(case.speed_step)} ({speeds.size} speeds"
                + (", refined in 1 km/h steps around the acceleration peaks of each train)" if case.resonance_refinement else ")")
            ),
            "points": ", ".join(f"x = {x:.2f} m" for x in case.output_points),
            "window": window,
            "lm71": (
                f"LM71 (4 × 250 kN at 1.6 m, 80 kN/m beyond 0.8 m) placed for the largest deflection: {lm71.basic.value * 1e3:.3f} mm "
                f"at x = {lm71.basic.x:.2f} m. α = {lm71.alpha:g}, {lm71.Phi_name} = {lm71.Phi:.3f} (L_Φ = {lm71.L_Phi:g} m), "
                f"deflection α·Φ·LM71 = {lm71.deflection * 1e3:.3f} mm."
            ),
            "phi_dyn": "φ'dyn = max|y_dyn| / max y_stat − 1 at the same point for the same train, y_stat from the same modes at rest.",
        },
        "trains": _train_rows(result),
        "design_effect": _design_effect(result),
        "figures": _figures(result, checks),
        "notes": list(result.notes),
        "n0": f"{result.n0:.3f} Hz",
    }
