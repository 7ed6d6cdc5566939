"""Evaluate every rule against an analysis: one record per rule, failures collected, never stopped."""

from __future__ import annotations

import operator
from dataclasses import dataclass

import pint

from eurocheck.analysis import AnalysisResult
from eurocheck.checks import expressions
from eurocheck.checks.quantities import QUANTITIES, NotComputed, Record, variables_for
from eurocheck.checks.rules import Rule, RuleSet
from eurocheck.units import ureg

PASS, FAIL, NOT_EVALUATED, NOT_APPLICABLE = "PASS", "FAIL", "NOT EVALUATED", "NOT APPLICABLE"

_COMPARE = {"<=": operator.le, "<": operator.lt, ">=": operator.ge, ">": operator.gt}


@dataclass(frozen=True)
class CheckResult:
    """The verdict of one rule. value and limit are in `unit` (the rule's display unit)."""

    rule: Rule
    status: str
    value: float | None = None
    limit: float | None = None
    unit: str = ""
    utilisation: float | None = None
    governing: Record | None = None
    reason: str = ""


def verdict(results: list[CheckResult]) -> str:
    """FAIL if any check fails; NOT VERIFIED if none fails but one could not be evaluated; else PASS."""
    applicable = [r for r in results if r.status != NOT_APPLICABLE]
    if any(r.status == FAIL for r in applicable):
        return "FAIL"
    if any(r.status == NOT_EVALUATED for r in applicable) or not applicable:
        return "NOT VERIFIED"
    return "PASS"


def evaluate(rule_sets: list[RuleSet], result: AnalysisResult) -> list[CheckResult]:
    variables = variables_for(result)
    return [evaluate_rule(rule, result, variables) for rule_set in rule_sets for rule in rule_set.rules]


def evaluate_rule(rule: Rule, result: AnalysisResult, variables: dict) -> CheckResult:
    for key, allowed in rule.applies_when.items():
        if variables[key] not in allowed:
            return CheckResult(rule, NOT_APPLICABLE, reason=f"applies when {key} is {' or '.join(allowed)}; here {variables[key]}")
    quantity = QUANTITIES[rule.quantity]
    unit = rule.display_unit
    try:
        limit = rule.limit.evaluate(variables, rule.tables)
    except expressions.OutOfRange as exc:
        return CheckResult(rule, NOT_EVALUATED, unit=unit, reason=f"the limit cannot be read: {exc}")
    limit_value = float(_quantity(limit).to(unit).magnitude)
    if rule.requires is not None and not rule.requires.evaluate(variables, rule.tables):
        return CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=f"precondition not met: {rule.requires_text}")
    try:
        records = quantity.read(result)
    except NotComputed as exc:
        return CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=str(exc))
    if not records:
        return CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=f"no values of {rule.quantity} were computed")
    pick = max if rule.statistic == "max" else min
    governing = pick(records, key=lambda r: r.value)
    value = float(ureg.Quantity(governing.value, quantity.unit).to(unit).magnitude)
    if rule.comparator in ("<=", "<"):
        utilisation = value / limit_value if limit_value != 0 else float("inf")
    else:
        utilisation = limit_value / value if value != 0 else float("inf")
    status = PASS if _COMPARE[rule.comparator](value, limit_value) else FAIL
    return CheckResult(rule, status, value, limit_value, unit, utilisation, governing)


def _quantity(value) -> pint.Quantity:
    return value if isinstance(value, pint.Quantity) else ureg.Quantity(value)
