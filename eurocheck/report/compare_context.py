"""Flat, formatted data for the comparison report and table."""

from __future__ import annotations

import numpy as np

from eurocheck import __version__
from eurocheck.checks.evaluate import NOT_APPLICABLE
from eurocheck.compare import RULE_SETS, Column, applicable, key_responses, overall_verdict, rows
from eurocheck.report.context import governing_text, kmh, report_date
from eurocheck.report.figures import Figure
from eurocheck.units import format_quantity, ureg


def cell_text(check) -> dict:
    if check is None:
        return {"status": "—", "status_class": "absent", "value": "", "detail": "not in this rule set"}
    if check.status == NOT_APPLICABLE:
        return {"status": "n/a", "status_class": "absent", "value": "", "detail": check.reason}
    unit = f"{ureg.Unit(check.unit):~P}" if check.unit else ""
    value = f"{format_quantity(check.value, '', 3).strip()} {unit}".strip() if check.value is not None else ""
    limit = f"{format_quantity(check.limit, '', 3).strip()} {unit}".strip() if check.limit is not None else ""
    detail = f"limit {limit}" if limit else ""
    if check.utilisation is not None:
        detail += f", utilisation {check.utilisation:.2f}"
    if check.reason:
        detail = check.reason
    if check.rule.override:
        detail += f"; override: {check.rule.override}"
    return {"status": check.status, "status_class": check.status.lower().replace(" ", "-"), "value": value, "detail": detail}


def table_rows(columns: list[Column]) -> list[dict]:
    out = []
    for row in rows(columns):
        rule = row["rule"]
        if not any(applicable(c) for c in row["cells"]):
            continue
        out.append(
            {
                "id": row["id"],
                "title": rule.title,
                "clause": f"{rule.standard}, {rule.clause}",
                "confidence": rule.confidence,
                "cells": [cell_text(c) for c in row["cells"]],
            }
        )
    return out


def response_rows(columns: list[Column]) -> list[dict]:
    keys = [key_responses(c) for c in columns]
    return [
        {"label": "first natural frequency n0", "cells": [f"{k['n0_Hz']:.3f} Hz" for k in keys]},
        {"label": "damping ratio", "cells": [f"{100 * k['damping_ratio']:.3f} %" for k in keys]},
        {
            "label": "peak deck acceleration",
            "cells": [_peak(k["deck_acceleration_max"], "m/s²", k["deck_acceleration_train"], k["deck_acceleration_speed_kmh"]) for k in keys],
        },
        {
            "label": "peak deck displacement",
            "cells": [_peak(None if k["deck_displacement_max_m"] is None else 1e3 * k["deck_displacement_max_m"], "mm", k["deck_displacement_train"], k["deck_displacement_speed_kmh"]) for k in keys],
        },
        {"label": "deflection α·Φ·LM71", "cells": [f"{1e3 * k['deflection_lm71_m']:.3g} mm" for k in keys]},
    ]


def _governing_note(columns: list[Column]) -> str:
    """The deck acceleration's governing case of each column; where no column has one (no crossing
    loaded the deck, or no acceleration rule applies), that is said instead of an empty list."""
    cases = [f"{c.name}: {governing_text(ch.governing)}" for c in columns for ch in c.checks if ch.rule.quantity == "deck_acceleration_z" and ch.governing is not None]
    return "Governing cases of the deck acceleration: " + ("; ".join(cases) if cases else "none (no column has a computed deck acceleration under a rule that applies)")


def _peak(value: float | None, unit: str, train: str | None, speed_kmh: float | None) -> str:
    if value is None:
        return "not computed (no deck response: the notes say why)"
    return f"{value:.3g} {unit} ({train} at {speed_kmh:.0f} km/h)"


def _envelope_figure(columns: list[Column], mode: str) -> Figure:
    """Acceleration envelopes: every train (rule sets), or the envelope over the trains of each
    variant on the union of their speeds, refinements included (variants), with every
    acceleration limit that applies."""
    curves, limits = [], []
    if mode == RULE_SETS:
        for r in columns[0].result.trains:
            curves.append((r.train.name, r.sweep.speeds * 3.6, r.speed_maxima("acceleration_max")))  # NaN: a gap where no crossing loaded the deck
    else:
        for column in columns:
            speeds = np.unique(np.concatenate([r.sweep.speeds for r in column.result.trains]))
            envelope = np.full(speeds.size, np.nan)
            for r in column.result.trains:
                # np.interp carries a NaN (no deck response at that speed) to the speeds beside it:
                # a failed speed stays a gap; outside the train's own speeds it has no value either
                inside = (speeds >= r.sweep.speeds.min()) & (speeds <= r.sweep.speeds.max())
                values = np.interp(speeds, r.sweep.speeds, r.speed_maxima("acceleration_max"))
                envelope = np.fmax(envelope, np.where(inside, values, np.nan))
            curves.append((column.name, speeds * 3.6, envelope))
    for column in columns:
        for check in column.checks:
            if check.rule.quantity == "deck_acceleration_z" and check.status != NOT_APPLICABLE and check.limit is not None:
                limits.append((f"{column.name}: {check.limit:g} m/s²", check.limit))
    return Figure("overlay_figure", (curves, "Max. deck acceleration [m/s²]", limits))


def build(columns: list[Column], mode: str) -> dict:
    first = columns[0].case
    title = "Comparison of rule sets" if mode == RULE_SETS else "Comparison of bridge variants"
    return {
        "title": title,
        "project": {"name": first.project.name, "reference": first.project.reference, "engineer": first.project.engineer, "client": first.project.client},
        "date": report_date(),
        "version": __version__,
        "verdict": overall_verdict(columns),
        "verdict_class": overall_verdict(columns).lower().replace(" ", "-"),
        "mode_text": (
            "One analysis of the bridge, judged by each rule set separately."
            if mode == RULE_SETS
            else "Each variant analysed in full and judged by its rules; the variants differ only in the keys listed."
        ),
        "columns": [
            {
                "name": c.name,
                "verdict": c.verdict,
                "verdict_class": c.verdict.lower().replace(" ", "-"),
                "input": c.case.path.name,
                "sha256": c.case.sha256,
                "rule_sets": ", ".join(rs.id for rs in c.rule_sets),
                "changes": "; ".join(c.case.variant_changes),
            }
            for c in columns
        ],
        "rows": table_rows(columns),
        "responses": response_rows(columns),
        "figure": _envelope_figure(columns, mode),
        "governing_note": _governing_note(columns),
        "speeds_note": "; ".join(f"{c.name}: {kmh(c.case.speed_min)} to {kmh(c.case.speed_max)}" for c in columns),
    }
