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
from eurocheck.bridges.model import NotAvailable
from eurocheck.report.figures import Figure
from eurocheck.solver import modal_moving_load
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
                "annex_c": "—" if result.annex_c_factor(r.train) is None else f"{result.annex_c_factor(r.train):.3f} → {format_quantity(result.annex_c_factor(r.train) * r.static_deflection_exact * 1e3, 'mm', 3)}",
                "resonance": ", ".join(f"{v * 3.6:.0f}" for v in result.resonance_speeds(r.train, 5) if result.case.speed_min <= v <= result.case.speed_max * 1.0000001) or "—",
                "peaks": ", ".join(f"{v * 3.6:.0f}" for v in _envelope_peaks(s)),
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


def _envelope_peaks(sweep, count: int = 3) -> list[float]:
    """Speeds of the highest local peaks of a train's acceleration envelope [m/s]."""
    envelope = sweep.acceleration_max.max(axis=1)
    padded = np.concatenate([[-np.inf], envelope, [-np.inf]])
    peaks = np.nonzero((envelope >= padded[:-2]) & (envelope >= padded[2:]))[0]
    best = peaks[np.argsort(envelope[peaks])[::-1][:count]]
    return sorted(float(sweep.speeds[i]) for i in best)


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


def _ttbi(result: AnalysisResult, checks: list[CheckResult]) -> dict | None:
    """The coupled analysis: per-train wheel and carbody maxima, profile statistics, time step."""
    if result.case.method != "ttbi":
        return None
    from eurocheck.ttbi.processing import maxima
    from eurocheck.ttbi.sweep import filtered_wheel_force

    settings = result.case.ttbi
    rows = []
    for r in result.trains:
        e, s = r.ttbi, r.sweep
        iu, ic, im = int(np.argmax(e.wheel_unloading)), int(np.argmax(e.carbody_acceleration)), int(np.argmin(e.min_wheel_force))
        seed = (lambda k: f", seed {e.seeds[k]}" if e.seeds else "")  # noqa: E731
        rows.append(
            {
                "train": r.train.name,
                "unloading": f"{e.wheel_unloading[iu]:.3f}",
                "unloading_at": f"{kmh(s.speeds[iu])}{seed(e.unloading_realisation[iu])}",
                "carbody": format_quantity(e.carbody_acceleration[ic], "m/s^2", 3),
                "carbody_at": f"{kmh(s.speeds[ic])}{seed(e.carbody_realisation[ic])}",
                "min_force": format_quantity(e.min_wheel_force[im] / 1e3, "kN", 3),
                "min_force_at": kmh(s.speeds[im]),
                "lift_off": ("yes" if e.lift_off.any() else "no") + (" (off the deck: yes)" if e.lift_off_elsewhere.any() else ""),
            }
        )
    first = result.trains[0].ttbi
    sigma = ""
    if first.profile_sigma_d1:
        measured = ", ".join(f"{1e3 * v:.2f}" for v in first.profile_sigma_d1)
        target = f"; PSD target {1e3 * first.profile_sigma_target:.2f} mm" if first.profile_sigma_target is not None else ""
        sigma = f"σ in the D1 band (3-25 m, 4th-order Butterworth): {measured} mm for the profiles used{target}."
    check = result.ttbi_step_check
    step = f"Time step {1e3 * first.time_step:.4f} ms (1/40 of the shortest contact or suspension period, within the track's stability limit; the bridge's modes are integrated exactly over each step)."
    if check is not None:
        crossings = check.get("crossings")
        if crossings and len(crossings) > 1:
            each = ", ".join(f"{c['train']} at {c['speed_kmh']:.0f} km/h" + (f", seed {c['seed']}" if c.get("seed") is not None else "") + f": {100 * c['relative_change']:.3f} %" for c in crossings)
            step += f" The governing crossings of the deck acceleration, the unloading, Nadal, the guiding forces and the Messina coefficients run again with half the step move their maxima by at most ({each})."
        else:
            step += f" The governing crossing ({check['train']} at {check['speed_kmh']:.0f} km/h) run again with half the step moves its maxima by {100 * check['relative_change']:.3f} %."
    curves_u = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.wheel_unloading) for r in result.trains]
    curves_c = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.carbody_acceleration) for r in result.trains]
    unloading_limits = [c.limit for c in checks if c.rule.quantity == "wheel_unloading" and c.limit is not None]
    comfort_limits = [c.limit for c in checks if c.rule.quantity == "carbody_acceleration" and c.limit is not None]
    figures = {
        "unloading": Figure("envelope_figure", (curves_u, "Max. wheel unloading 1 − Q/Q0 [-]"), {"limit": unloading_limits[0] if unloading_limits else None, "limit_label": "limit" if unloading_limits else ""}),
        "carbody": Figure("envelope_figure", (curves_c, "Max. carbody acceleration [m/s²]"), {"limit": comfort_limits[0] if comfort_limits else None, "limit_label": "limit" if comfort_limits else ""}),
    }
    governing = (result.ttbi_governing or {}).get("wheel_unloading")
    if governing is not None:
        train_name, speed, _, crossing_result, _ = governing
        wheel = maxima(crossing_result, result.bridge.deck_length).unloading_wheel  # the wheel the unloading check found
        t0 = -crossing_result.x_front0 / crossing_result.speed + crossing_result.wheel_offsets[wheel] / crossing_result.speed
        figures["wheel_force"] = Figure(
            "history_figure",
            (
                crossing_result.time - t0,
                filtered_wheel_force(crossing_result, wheel) / 1e3,
                "Wheel force, 20 Hz low-pass [kN]",
                f"{train_name} at {kmh(speed)}: " + (f"wheel {wheel + 1} (wheelset {wheel // 2 + 1}, {'left' if wheel % 2 == 0 else 'right'})" if settings.model == "3d" else f"wheelset {wheel + 1}"),
                result.bridge.deck_length / crossing_result.speed,
            ),
            {"xlabel": "Time from the wheelset's arrival on the deck [s]", "exit_label": " the wheelset leaves the deck"},
        )
    safety_rows = []
    if settings.model == "3d":
        safety_rows = _running_safety_rows(result)
        figures.update(_running_safety_figures(result, checks))
    return {
        "safety_rows": safety_rows,
        "hunting": [_hunting_text(h) for h in result.vehicle_critical_speeds],
        "settings": (
            f"Track model '{settings.track}', {settings.contact} wheel-rail contact, irregularity '{settings.irregularity}'"
            + (f" ({settings.realisations} realisation(s), seeds from {settings.seed})" if first.seeds else "")
            + f", {format_quantity(settings.approach, 'm', 3)} of track before and after the deck."
        ),
        "sigma": sigma,
        "step": step,
        "rows": rows,
        "figures": figures,
    }


#: The 3D running-safety and lateral maxima the report lists: SafetyEnvelope key, label, SI unit, shown unit.
RUNNING_SAFETY_ROWS = (
    ("nadal", "Nadal quotient Y/Q", "", ""),
    ("unloading", "Wheel unloading 1 − Q/Q0", "", ""),
    ("guiding_force_sum", "Sum of guiding forces ΣY, 2 m mean", "N", "kN"),
    ("instability_rms", "ΣY sliding rms (instability)", "N", "kN"),
    ("overturning", "Overturning coefficient C_ovt", "", ""),
    ("derailment", "Derailment coefficient C_d", "", ""),
    ("carbody_lateral_acceleration", "Lateral carbody acceleration", "m/s^2", "m/s^2"),
    ("deck_lateral_acceleration", "Lateral deck acceleration", "m/s^2", "m/s^2"),
    ("wheelset_lateral_offset", "Wheelset lateral offset", "m", "mm"),
)


def _running_safety_rows(result: AnalysisResult) -> list[dict]:
    """Per train and quantity of the 3D model: the largest value over the speeds, the speed and
    realisation that gave it and the governing wheel (or wheelset) with its position."""
    rows = []
    rigid_deck = not result.bridge.as_modal().has_lateral
    for r in result.trains:
        e, speeds = r.ttbi, r.sweep.speeds
        if e.running_safety is None:
            continue
        for key, label, unit, shown in RUNNING_SAFETY_ROWS:
            values = e.running_safety.values[key]
            if key == "deck_lateral_acceleration" and rigid_deck:
                rows.append({"train": r.train.name, "quantity": label, "value": "not computed", "at": "", "where": "laterally rigid deck (no lateral shapes)"})
                continue
            if not np.any(np.isfinite(values)):
                rows.append({"train": r.train.name, "quantity": label, "value": "not computed", "at": "", "where": ""})
                continue
            i = int(np.nanargmax(values))
            value = format_quantity(ureg.Quantity(values[i], unit).to(shown).magnitude, shown, 3) if unit else f"{values[i]:.3f}"
            seed = f", seed {e.seeds[e.running_safety.realisation[key][i]]}" if e.seeds else ""
            rows.append({"train": r.train.name, "quantity": label, "value": value, "at": f"{kmh(speeds[i])}{seed}", "where": e.running_safety.where[key][i]})
        flange = [kmh(v) for v, touched in zip(speeds, e.running_safety.flange_contact) if touched]
        rows.append({"train": r.train.name, "quantity": "Flange contact on the deck", "value": "yes" if flange else "no", "at": ", ".join(flange), "where": ""})
    return rows


def _hunting_text(h) -> str:
    """One vehicle train's linear critical speed as a sentence."""
    where = f"equivalent conicity {h.conicity:.3f} at {1e3 * h.amplitude:g} mm, searched {kmh(h.searched[0])} to {kmh(h.searched[1])}"
    if h.finding == "boundary":
        return f"{h.train}: {kmh(h.speed)}, hunting at {h.frequency:.2f} Hz, mostly {h.dominant_body} ({where})."
    if h.finding == "stable":
        return f"{h.train}: stable over the whole search ({where})."
    if h.finding == "not evaluated":
        return f"{h.train}: not evaluated: {h.reason}."
    return f"{h.train}: already unstable at the lowest searched speed ({where})."


def _running_safety_figures(result: AnalysisResult, checks: list[CheckResult]) -> dict[str, Figure]:
    """Nadal and the guiding forces against speed, every train; the governing Nadal wheel's history."""
    from eurocheck.ttbi.outcome3d import nadal_wheel_history

    def limit_of(quantity: str, plot_unit: str = ""):
        """The least limit of the checks of `quantity`, in the plot's unit (a limit is in its rule's unit)."""
        limits = [ureg.Quantity(c.limit, c.unit).to(plot_unit).magnitude for c in checks if c.rule.quantity == quantity and c.limit is not None]
        return {"limit": min(limits), "limit_label": "least limit"} if limits else {}

    trains = [r for r in result.trains if r.ttbi.running_safety is not None]
    nadal = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.running_safety.values["nadal"]) for r in trains]
    guiding = [(r.train.name, r.sweep.speeds * 3.6, r.ttbi.running_safety.values["guiding_force_sum"] / 1e3) for r in trains]
    figures = {
        "nadal": Figure("envelope_figure", (nadal, "Max. Nadal quotient Y/Q [-]"), limit_of("nadal_index")),
        "guiding": Figure("envelope_figure", (guiding, "Max. sum of guiding forces, 2 m mean [kN]"), limit_of("guiding_force_sum", "kN")),
    }
    governing = (result.ttbi_governing or {}).get("nadal")
    if governing is not None:
        train_name, speed, _, view, _ = governing
        history = nadal_wheel_history(view, result.bridge.deck_length)
        if history is not None:
            title = f"{train_name} at {kmh(speed)}: {history.label}"
            options = {"xlabel": "Time from the wheel's arrival on the deck [s]", "exit_label": " the wheel leaves the deck"}
            figures["nadal_history"] = Figure("history_figure", (history.time, history.nadal, "Y/Q, 20 Hz low-pass [-]", title, history.deck_exit), options)
            figures["lateral_force_history"] = Figure("history_figure", (history.time, history.Y / 1e3, "Lateral force Y, 20 Hz low-pass [kN]", title, history.deck_exit), options)
    return figures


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
        curves_a.append((r.train.name, s.speeds * 3.6, s.acceleration_max.max(axis=1)))
        curves_d.append((r.train.name, s.speeds * 3.6, s.displacement_max.max(axis=1) * 1e3))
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
        if h is None:
            continue
        column = int(np.argmax(np.abs(h.acceleration if key == "deck_acceleration_z" else h.displacement).max(axis=0)))
        values = (h.acceleration if key == "deck_acceleration_z" else h.displacement)[:, column] * scale
        title = f"{h.train} at {kmh(h.speed)}, x = {h.points[column]:.2f} m (sampled, exact at the samples)"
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
            "solver": _solver_text(result),
            "modes": _mode_rows(result),
            "modes_text": (
                f"{result.bridge.frequencies.size} mode(s), up to {result.max_mode_frequency:.2f} Hz ({next_mode}). "
                f"EN 1990 A2.4.4.2.1(4)P asks for every mode up to max(30 Hz, 1.5 n0, n3) = {result.frequency_limit:.2f} Hz."
            ),
            "damping": _damping_text(result),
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
                f"L_Φ = {lm71.L_Phi:.2f} m{_cover_text(case)}. Governing deflection α·Φ·{lm71.per_span[0].model if len(lm71.per_span) == 1 else 'load'} = {lm71.deflection * 1e3:.3f} mm."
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
        "n0": f"{result.n0:.3f} Hz",
    }


def _solver_text(result: AnalysisResult) -> str:
    step = f"step {1e3 * result.trains[0].sweep.time_step:.3f} ms"
    if result.case.method == "ttbi":
        return (
            "Coupled train-track-bridge interaction in the vertical plane: the bridge by its modes, every vehicle as rigid carbodies "
            "and bogies (bounce, pitch) and wheelsets (bounce) joined by linear primary and secondary suspensions, Hertzian one-sided "
            "(or rigid) wheel-rail contact, integrated by Zhai's explicit two-step method (1996), the bridge's modes by their exact solution over each step. Wheel forces low-pass filtered at "
            "20 Hz (4th-order Butterworth, zero phase) for the unloading 1 − Q/Q0; carbody accelerations above the bogies band-passed "
            "0.4-4 Hz; both maxima taken while the wheel or the bogie is over the deck; deck maxima over the whole passage."
        )
    shapes = "a simple span's sines as Hermite cubics, " if result.bridge.beam is not None else ""
    return (
        f"Moving constant axle loads, modal superposition over piecewise-cubic mode shapes ({shapes}{result.bridge.modal.shapes.breakpoints.size - 1} "
        "pieces). While every axle stays on one piece the modal force is a cubic in time and the modal equation is solved exactly "
        "(cubic particular solution plus free vibration); the solution is carried from one axle-breakpoint crossing to the next and "
        f"sampled on a uniform grid ({step}, {modal_moving_load.SAMPLES_PER_PERIOD} samples per period of the highest frequency), "
        f"exact at the samples. Between samples within {100 * modal_moving_load.CANDIDATE_MARGIN:g} % of the maximum whose slopes "
        "change sign the crest is solved exactly (Newton's method on the exact derivative, split where an axle crosses a kink of a "
        "shape, such as a support); the free vibration after the last axle is followed until a bound on it falls below the maximum."
    )


def _damping_text(result: AnalysisResult) -> str:
    z = result.bridge.damping_ratios
    if np.ptp(z) == 0:
        return f"ζ = {100 * z[0]:.3f} % for every mode: {result.damping.source}."
    return f"ζ = {100 * z.min():.3f} % to {100 * z.max():.3f} % by mode: {result.damping.source}."


def _cover_text(case) -> str:
    if case.cover_depth is None or case.cover_depth <= 1.0:
        return ""
    return f", reduced for {case.cover_depth:.2f} m of cover (EN 1991-2 6.4.5.2(4))"
