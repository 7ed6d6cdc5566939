"""What-if comparisons: one bridge under several rule sets, or several variants of a bridge."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from eurocheck import analysis
from eurocheck.analysis import AnalysisResult
from eurocheck.checks import selection
from eurocheck.checks.evaluate import NOT_APPLICABLE, CheckResult, evaluate, verdict
from eurocheck.checks.rules import RuleSet
from eurocheck.config.loader import Case
from eurocheck.errors import InputError, Problem

RULE_SETS, VARIANTS = "rule_sets", "variants"


@dataclass(frozen=True)
class Column:
    """One column of a comparison: a case judged by some rule sets."""

    name: str
    case: Case
    result: AnalysisResult
    rule_sets: tuple[RuleSet, ...]
    checks: tuple[CheckResult, ...]

    @property
    def verdict(self) -> str:
        return verdict(list(self.checks))


def overall_verdict(columns: list[Column]) -> str:
    """FAIL if a column fails, NOT VERIFIED if one is not verified, else PASS."""
    verdicts = {c.verdict for c in columns}
    return "FAIL" if "FAIL" in verdicts else "NOT VERIFIED" if "NOT VERIFIED" in verdicts else "PASS"


def by_rule_sets(case: Case, set_ids: list[str], progress: Callable[[str], None] | None = None, workers: int | None = None) -> list[Column]:
    """One analysis of `case`, judged by each shipped rule set in `set_ids` separately.

    The user's rule files of bridge.toml join every column; an override applies wherever its
    rule is, and one whose rule is in no column is an input error. `workers` as in analysis.run.
    """
    if len(set_ids) < 2 or len(set(set_ids)) < len(set_ids):
        expected = "two or more different rule sets (--sets A --sets B), or several input files, or [[variants]] in the file"
        raise InputError([Problem(str(case.path), "--sets", expected, ", ".join(set_ids) or "none")])
    chosen = [selection.select(_without_overrides(case), [set_id]) for set_id in set_ids]
    overridden = selection.apply_overrides(case, [rs for sets in chosen for rs in sets])
    by_id = {rule.id: rule for rs in overridden for rule in rs.rules}
    result = analysis.run(case, progress=progress, workers=workers)
    columns = []
    for set_id, sets in zip(set_ids, chosen):
        sets = [dataclasses.replace(rs, rules=tuple(by_id[r.id] for r in rs.rules)) for rs in sets]
        columns.append(Column(set_id, case, result, tuple(sets), tuple(evaluate(sets, result))))
    return columns


def by_variants(cases: list[Case], set_ids: list[str] | None = None, progress: Callable[[str], None] | None = None, workers: int | None = None) -> list[Column]:
    """Every case analysed (its sweeps with `workers` as in analysis.run) and judged by its own
    rule choice (or by `set_ids` for all)."""
    names = [c.variant or c.path.stem for c in cases]
    if len(set(names)) < len(names):
        names = [f"{c.path.parent.name}/{n}" for c, n in zip(cases, names)]
    columns = []
    for name, case in zip(names, cases):
        sets = selection.select(case, set_ids)
        result = analysis.run(case, progress=(lambda train, name=name: progress(f"{name}: {train}")) if progress else None, workers=workers)
        columns.append(Column(name, case, result, tuple(sets), tuple(evaluate(sets, result))))
    return columns


def _without_overrides(case: Case) -> Case:
    return dataclasses.replace(case, rules=case.rules.model_copy(update={"override": []}))


def rows(columns: list[Column]) -> list[dict]:
    """Rows of the side-by-side table: one per topic (rules of different sets that check the same
    thing) or per rule id, in order of first appearance, with each column's check or None.

    Within a column the applicable check of a topic is taken; a column with two applicable checks
    of one topic shows them on rows of their own.
    """
    keyed: list[dict[str, CheckResult]] = []
    for column in columns:
        mine: dict[str, CheckResult] = {}
        applicable_topics = [c.rule.topic for c in column.checks if c.rule.topic and applicable(c)]
        for check in column.checks:
            topic = check.rule.topic
            shared = topic and applicable_topics.count(topic) <= 1
            key = f"topic:{topic}" if shared else check.rule.id
            if key not in mine or (applicable(check) and not applicable(mine[key])):
                mine[key] = check
        keyed.append(mine)
    order: dict[str, CheckResult] = {}
    for mine in keyed:
        for key, check in mine.items():
            if key not in order or (applicable(check) and not applicable(order[key])):
                order[key] = check
    return [{"id": key, "rule": first.rule, "cells": [mine.get(key) for mine in keyed]} for key, first in order.items()]


def key_responses(column: Column) -> dict:
    """The numbers that explain a verdict, in SI units (speeds in km/h); the deck's maxima None
    (with their train and speed) where no sweep holds a deck response (TrainResponse.speed_maxima)."""
    result = column.result
    keys = {"n0_Hz": result.n0, "damping_ratio": result.damping.ratio}
    for prefix, attribute, value_key in (("deck_acceleration", "acceleration_max", "deck_acceleration_max"), ("deck_displacement", "displacement_max", "deck_displacement_max_m")):
        train, i, value = None, None, -np.inf
        for r in result.trains:
            per_speed = r.speed_maxima(attribute)
            if np.any(np.isfinite(per_speed)) and np.nanmax(per_speed) > value:
                train, i = r, int(np.nanargmax(per_speed))
                value = float(per_speed[i])
        keys[value_key] = None if train is None else value
        keys[prefix + "_train"] = None if train is None else train.train.name
        keys[prefix + "_speed_kmh"] = None if train is None else round(float(train.sweep.speeds[i]) * 3.6, 6)
    keys["deflection_lm71_m"] = result.lm71.deflection
    return keys


def applicable(check: CheckResult | None) -> bool:
    return check is not None and check.status != NOT_APPLICABLE
