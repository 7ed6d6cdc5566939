"""Flat, already formatted data for the report template and the terminal table."""

from __future__ import annotations

import datetime as dt
import math
import os

import numpy as np

from eurocheck import __version__
from eurocheck.analysis import AnalysisResult, TrainResponse
from eurocheck.checks.evaluate import NOT_APPLICABLE, CheckResult, verdict
from eurocheck.checks.quantities import QUANTITIES, Record
from eurocheck.checks.rules import RuleSet
from eurocheck.bridges.model import NotAvailable
from eurocheck.report import method_text
from eurocheck.report.figures import Figure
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
        annex_c = result.annex_c_factor(r.train)
        row = {
            "train": r.train.name,
            "axles": r.train.axle_count,
            "length": f"{r.train.length:.3f} m",
            "load": format_quantity(r.train.total_load / 1e3, "kN", 5),
            "source": r.train.source,
            "static": format_quantity(r.static_displacement.max() * 1e3, "mm", 3),
            "static_exact": format_quantity(r.static_deflection_exact * 1e3, "mm", 3),
            "annex_c": "—" if annex_c is None else f"{annex_c:.3f} → {format_quantity(annex_c * r.static_deflection_exact * 1e3, 'mm', 3)}",
            "resonance": ", ".join(f"{v * 3.6:.0f}" for v in result.resonance_speeds(r.train, 5) if result.case.speed_min <= v <= result.case.speed_max * 1.0000001) or "—",
        }
        row.update(_dynamic_columns(result, r))
        rows.append(row)
    return rows


def _dynamic_columns(result: AnalysisResult, r: TrainResponse) -> dict:
    """The sweep's columns of a train's row; "not computed" where the sweep holds no deck response
    (every TTBI crossing failed, the notes say why; or ttbi.bridge = "rigid"), never its zeros."""
    if not r.deck_computed.any():
        absent = dict.fromkeys(("acc_max", "dis_max", "phi_dyn", "design_factor", "design_deflection"), "not computed")
        return absent | dict.fromkeys(("acc_speed", "dis_speed", "phi_dyn_speed", "peaks"), "—") | {"design_deflection_value": math.nan}
    speeds = r.sweep.speeds
    acc, dis = r.speed_maxima("acceleration_max"), r.speed_maxima("displacement_max")
    ia, idd = int(np.nanargmax(acc)), int(np.nanargmax(dis))
    design = result.design_factor(r)
    return {
        "acc_max": format_quantity(acc[ia], "m/s^2", 3),
        "acc_speed": kmh(speeds[ia]),
        "dis_max": format_quantity(dis[idd] * 1e3, "mm", 3),
        "dis_speed": kmh(speeds[idd]),
        "phi_dyn": f"{r.phi_dyn:.3f}",
        "phi_dyn_speed": kmh(r.phi_dyn_speed),
        "design_factor": f"{design:.3f}",
        "design_deflection": format_quantity(design * r.static_deflection_exact * 1e3, "mm", 3),
        "design_deflection_value": design * r.static_deflection_exact,
        "peaks": ", ".join(f"{v * 3.6:.0f}" for v in _envelope_peaks(speeds, acc)),
    }


def _design_effect(result: AnalysisResult) -> dict:
    """EN 1991-2 6.4.6.5(3) in deflection terms: (1 + phi'_dyn + phi''/2) x train against Phi x LM71;
    a train without a computed deck response is named, and decides nothing."""
    rows = _train_rows(result)
    computed = [r for r in rows if math.isfinite(r["design_deflection_value"])]
    missing = [r["train"] for r in rows if not math.isfinite(r["design_deflection_value"])]
    lm71 = result.lm71.deflection
    lm71_name = f"α·{result.lm71.Phi_name.replace('Phi', 'Φ')}·LM71"
    effect = {"phi_double_prime": f"{result.phi_double_prime:.4f}", "lm71": format_quantity(lm71 * 1e3, "mm", 3)}
    if not computed:
        return effect | {"worst_train": "no train's deck response was computed", "worst": "not computed", "conclusion": "not decided, as no dynamic deflection was computed."}
    worst = max(computed, key=lambda r: r["design_deflection_value"])
    governs = "the dynamic analysis (" + worst["train"] + ")" if worst["design_deflection_value"] > lm71 else lm71_name
    if missing and governs == lm71_name:
        governs = f"{lm71_name} (of the trains computed; not computed: {', '.join(missing)})"
    return effect | {"worst_train": worst["train"], "worst": worst["design_deflection"], "conclusion": f"{governs} governs."}


def _envelope_peaks(speeds: np.ndarray, envelope: np.ndarray, count: int = 3) -> list[float]:
    """Speeds [m/s] of the highest local peaks of a train's acceleration envelope (NaN where no
    crossing loaded the deck)."""
    envelope = np.where(np.isnan(envelope), -np.inf, envelope)
    padded = np.concatenate([[-np.inf], envelope, [-np.inf]])
    peaks = np.nonzero((envelope >= padded[:-2]) & (envelope >= padded[2:]))[0]
    best = peaks[np.argsort(envelope[peaks])[::-1][:count]]
    return sorted(float(speeds[i]) for i in best if np.isfinite(envelope[i]))


def _mode_rows(result: AnalysisResult) -> list[dict]:
    b = result.bridge
    return [
        {
            "j": j + 1,
            "label": label,
            "frequency": f"{f:.3f} Hz",
            "damping": f"{100 * z:.3f} %",
            "modal_mass": format_quantity(m / 1e3, "t", 4) if m != 1.0 else "1 kg (shapes mass-normalised)",
        }
        for j, (label, f, z, m) in enumerate(zip(b.mode_labels, b.frequencies, b.damping_ratios, b.modal_masses))
    ]


def _static_rows(result: AnalysisResult) -> list[dict]:
    """Every static effect the checks use, with its factors, for the method statement."""
    lm71 = result.lm71
    phi = lm71.Phi_name.replace("Phi", "Φ")
    rows = []
    for case, comfort in zip(lm71.per_span, lm71.comfort):
        label = f"span {case.span_index + 1} (L = {case.span:g} m)" if len(lm71.per_span) > 1 else f"span L = {case.span:g} m"
        rows.append({"effect": f"deflection, {label}", "model": case.model, "basic": f"{case.basic * 1e3:.3f} mm", "factors": f"α = {case.alpha:g}, {phi} = {case.Phi:.3f}", "value": f"{case.value * 1e3:.3f} mm", "x": f"{case.x:.2f} m"})
        rows.append({"effect": f"comfort deflection, {label}", "model": "LM71", "basic": f"{comfort.basic * 1e3:.3f} mm", "factors": f"α = 1, {phi} = {comfort.Phi:.3f}", "value": f"{comfort.value * 1e3:.3f} mm", "x": f"{comfort.x:.2f} m"})
    if lm71.end_rotation is not None:
        r = lm71.end_rotation
        rows.append({"effect": "deck-end rotation (information: limit not sourced)", "model": r.model, "basic": f"{r.basic * 1e3:.4f} mrad", "factors": f"α = {r.alpha:g}, {phi} = {r.Phi:.3f}", "value": f"{r.value * 1e3:.4f} mrad", "x": f"{r.x:.2f} m"})
    if lm71.twist is not None:
        t = lm71.twist
        rows.append({"effect": "deck twist over 3 m", "model": t.model, "basic": f"{t.basic * 1e3:.4f} mm", "factors": f"α = {t.alpha:g}, {phi} = {t.Phi:.3f}", "value": f"{t.value * 1e3:.4f} mm", "x": f"{t.x:.2f} m"})
    return rows


def _pn_rows(result: AnalysisResult) -> list[dict]:
    pn = result.pn
    if pn is None:
        return []
    kNm = lambda M: format_quantity(M / 1e3, "kN*m", 5)  # noqa: E731
    MPa = lambda s: format_quantity(s / 1e6, "MPa", 4)  # noqa: E731
    mm = lambda w: format_quantity(w * 1e3, "mm", 3)  # noqa: E731
    return [
        {"symbol": "α_k, φ", "text": f"{pn.alpha_k:.3f}, {pn.phi:.3f}", "meaning": "load class factor, PN dynamic coefficient 1.44/(√L − 0.2) + 0.82"},
        {"symbol": "M_usk, M_uk", "text": f"{kNm(pn.M_usk)}, {kNm(pn.M_uk)}", "meaning": "live-load moment at midspan (α_k·LM71), with φ"},
        {"symbol": "M_gk, M_o", "text": f"{kNm(pn.M_gk)}, {kNm(pn.M_o)}", "meaning": "dead-load moment g_k L²/8; design moment γ_g M_gk + γ_f M_uk"},
        {"symbol": "w(M_usk), w(M_uk), w(M_gk)", "text": f"{mm(pn.w_usk)}, {mm(pn.w_uk)}, {mm(pn.w_gk)}", "meaning": "midspan deflections"},
        {"symbol": "σ_ao, σ_bo", "text": f"{MPa(pn.sigma_ao)}, {MPa(pn.sigma_bo)}", "meaning": "ULS stresses, steel bottom fibres and concrete slab"},
        {"symbol": "σ_ak, σ_bk", "text": f"{MPa(pn.sigma_ak)}, {MPa(pn.sigma_bk)}", "meaning": "fatigue stresses under M_uk + M_gk"},
    ]


def _bridge_line(result: AnalysisResult) -> str:
    case = result.case
    tail = f"{case.material.replace('_', ' ')}, {case.track_type} track, line speed {kmh(case.max_speed)}"
    if case.bridge_type == "simply_supported":
        return f"Simply supported span L = {case.span:g} m, {tail}"
    spans = " + ".join(f"{L:g}" for L in case.spans)
    if case.bridge_type == "continuous":
        kind = "Series of simply supported spans" if case.continuity == "simply_supported_spans" else "Continuous girder"
        return f"{kind} {spans} m, {tail}"
    return f"Modal bridge ({case.modal.path.name}), spans {spans} m, {tail}"


def _figures(result: AnalysisResult, checks: list[CheckResult]) -> dict[str, Figure]:
    acc_limits = [c for c in checks if c.rule.quantity == "deck_acceleration_z" and c.status != NOT_APPLICABLE and c.limit is not None]
    acc_limit = acc_limits[0] if acc_limits else None
    curves_a, curves_d = [], []
    for r in result.trains:
        s = r.sweep
        curves_a.append((r.train.name, s.speeds * 3.6, r.speed_maxima("acceleration_max")))  # NaN: a gap where no crossing loaded the deck
        curves_d.append((r.train.name, s.speeds * 3.6, r.speed_maxima("displacement_max") * 1e3))
    gov_a = acc_limit.governing if acc_limit is not None and acc_limit.governing is not None else None
    figures = {
        "acceleration_envelope": Figure(
            "envelope_figure",
            (curves_a, "Max. deck acceleration [m/s²]"),
            {
                "limit": acc_limit.limit if acc_limit else None,
                "limit_label": f"limit {acc_limit.limit:g} m/s² ({acc_limit.rule.clause})" if acc_limit else "",
                "governing": (gov_a.speed * 3.6, gov_a.value) if gov_a is not None else None,
            },
        ),
        "displacement_envelope": Figure("envelope_figure", (curves_d, "Max. deck displacement [mm]")),
    }
    for key, label, scale, limit in (
        ("deck_acceleration_z", "Deck acceleration [m/s²]", 1.0, acc_limit.limit if acc_limit else None),
        ("deck_displacement_z", "Deck displacement [mm]", 1e3, None),
    ):
        h = result.histories.get(key)
        figures[key + "_history"] = None  # no history where no crossing loaded the deck
        if h is None:
            continue
        column = int(np.argmax(np.abs(h.acceleration if key == "deck_acceleration_z" else h.displacement).max(axis=0)))
        values = (h.acceleration if key == "deck_acceleration_z" else h.displacement)[:, column] * scale
        how = "the coupled crossing's output samples" if result.case.method == "ttbi" else "sampled, exact at the samples"  # (the time integration is not exact)
        title = f"{h.train} at {kmh(h.speed)}, x = {h.points[column]:.2f} m ({how})"
        figures[key + "_history"] = Figure("history_figure", (h.time, values, label, title, h.last_axle_exit, limit))
    return figures


#: Quantities of the moving-load sweep: the checks that Figure 6.9 waives where it requires no
#: dynamic analysis ("at resonance acceleration check ... not required").
SWEEP_QUANTITIES = ("deck_acceleration_z", "deck_displacement_z")


def figure_6_9_summary(result: AnalysisResult, checks: list[CheckResult]) -> dict:
    """EN 1991-2 Figure 6.9 as sentences: the decision, the branch and why, each condition looked
    at, and what the code then requires (with the verdict it requires where it waives the
    dynamic checks this run made anyway). Empty where the analysis made no decision."""
    decision = result.dynamic_analysis
    if decision is None:
        return {}
    statement = f"EN 1991-2 Figure 6.9: dynamic analysis {'required' if decision.required else 'not required'} (branch: {decision.branch}). {decision.reason[0].upper()}{decision.reason[1:]}."
    requires = f"The code requires {decision.code_requires}."
    if not decision.required:
        swept = [c for c in checks if c.rule.quantity in SWEEP_QUANTITIES and c.status != NOT_APPLICABLE]
        without = [c for c in checks if c.rule.quantity not in SWEEP_QUANTITIES]
        ran = ", ".join(f"{c.rule.id} {c.status}" for c in swept) or "none"
        requires += (
            f" The moving-load analysis was run all the same and its checks are reported ({ran}); the verdict the code requires, "
            f"from the checks without them, is {verdict(without)} (with them: {verdict(checks)})."
        )
    return {"statement": statement, "code_requires": requires, "conditions": [c.describe() for c in decision.conditions], "source": decision.source}


def _ttbi(result: AnalysisResult, checks: list[CheckResult]) -> dict | None:
    """The coupled analysis's section (`ttbi_context`), None for a moving-load run."""
    if result.case.method != "ttbi":
        return None
    from eurocheck.report.ttbi_context import ttbi_section  # it imports this module's kmh

    return ttbi_section(result, checks)


def build(result: AnalysisResult, checks: list[CheckResult], rule_sets: list[RuleSet]) -> dict:
    """Everything the report shows, as strings, lists and dicts of strings."""
    case = result.case
    overall = verdict(checks)
    speeds = case.speeds()
    lm71 = result.lm71
    figure_6_9 = figure_6_9_summary(result, checks)
    try:
        next_mode = f"next mode {result.first_omitted_mode_frequency:.2f} Hz"
    except NotAvailable:
        next_mode = "no higher mode known"
    return {
        "title": "Design verification report: dynamic behaviour of a railway bridge",
        "project": {
            "name": case.project.name,
            "reference": case.project.reference,
            "engineer": case.project.engineer,
            "client": case.project.client,
        },
        "bridge_line": _bridge_line(result),
        "analysis_kind": "coupled train-track-bridge interaction analysis" if case.method == "ttbi" else "EN 1991-2 moving-load analysis",
        "date": report_date(),
        "version": __version__,
        "input_file": case.path.name,
        "input_sha256": case.sha256,
        "verdict": overall,
        "verdict_class": overall.lower().replace(" ", "-"),
        "code_verdict": figure_6_9.get("code_requires", ""),
        "checks": check_rows(checks),
        "not_applicable": not_applicable_rows(checks),
        "rule_sets": [{"id": rs.id, "title": rs.title, "standard": rs.standard, "file": os.path.basename(rs.file)} for rs in rule_sets],
        "inputs": [{"key": s.key, "text": s.text, "origin": s.origin, "note": s.note} for s in case.settings],
        "defaults": [{"key": s.key, "text": s.text, "note": s.note} for s in case.defaults_applied],
        "method": {
            "model": result.bridge.description[0].upper() + result.bridge.description[1:] + ".",
            "solver": method_text.solver_text(result),
            "modes": _mode_rows(result),
            "modes_text": (
                f"{result.bridge.frequencies.size} mode(s), up to {result.max_mode_frequency:.2f} Hz ({next_mode}). "
                f"EN 1990 A2.4.4.2.1(4)P asks for every mode up to max(30 Hz, 1.5 n0, n3) = {result.frequency_limit:.2f} Hz."
            ),
            "damping": method_text.damping_text(result),
            "speeds": (
                f"{kmh(speeds[0])} to {kmh(speeds[-1])} in steps of {kmh(case.speed_step)} ({speeds.size} speeds"
                + (", refined in 1 km/h steps around the acceleration peaks of each train)" if case.resonance_refinement else ")")
            ),
            "points": ", ".join(f"x = {x:.2f} m" for x in case.output_points),
            "window": figure_6_9.get("statement", ""),
            "figure_6_9_conditions": figure_6_9.get("conditions", []),
            "figure_6_9_source": figure_6_9.get("source", ""),
            "lm71": (
                f"Static load models {', '.join(lm71.models)} (LM71: 4 × 250 kN at 1.6 m and 80 kN/m wherever unfavourable; SW/0, SW/2: two patches "
                f"moved as a whole) placed in their worst positions on the influence lines. α = {lm71.alpha:g}, {lm71.Phi_name.replace('Phi', 'Φ')} with "
                f"L_Φ = {lm71.L_Phi:.2f} m{method_text.cover_text(case)}. Governing deflection α·Φ·{lm71.per_span[0].model if len(lm71.per_span) == 1 else 'load'} = {lm71.deflection * 1e3:.3f} mm."
                + ("" if lm71.twist is not None else f" Deck twist: {lm71.twist_reason}.")
            ),
            "static_rows": _static_rows(result),
            "phi_dyn": "φ'dyn = max|y_dyn| / max y_stat − 1 at the same point for the same train, y_stat from the same modes at rest.",
        },
        "trains": _train_rows(result),
        "pn_rows": _pn_rows(result),
        "ttbi": _ttbi(result, checks),
        "design_effect": _design_effect(result),
        "figures": _figures(result, checks),
        "notes": list(result.notes),
        "limitations": method_text.limitations(case),
        "n0": f"{result.n0:.3f} Hz",
    }
