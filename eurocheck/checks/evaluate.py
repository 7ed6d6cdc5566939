"""Evaluate every rule against an analysis: one record per rule, failures collected, never stopped."""

from __future__ import annotations

import dataclasses
import math
import operator
from collections.abc import Callable
from dataclasses import dataclass

from eurocheck.analysis import AnalysisResult
from eurocheck.checks import expressions
from eurocheck.checks.quantities import NAMED_INPUTS, QUANTITIES, Incomplete, NotComputed, Record, Unknown, variables_for
from eurocheck.checks.rules import Rule, RuleSet
from eurocheck.units import pint, ureg  # pint as units imports it: without Dask

PASS, FAIL, NOT_EVALUATED, NOT_APPLICABLE = "PASS", "FAIL", "NOT EVALUATED", "NOT APPLICABLE"

_COMPARE = {"<=": operator.le, "<": operator.lt, ">=": operator.ge, ">": operator.gt}
#: What an expression can raise at evaluation: ExpressionError (DomainError for the values,
#: UnitsError for the operands) and OutOfRange (a table read beyond its data).
_CANNOT_EVALUATE = (expressions.ExpressionError, expressions.OutOfRange)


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
    #: "NAME = value" for each rule default used because bridge.toml's [rules.inputs] lacks NAME
    defaults: tuple[str, ...] = ()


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
    given = result.case.rules.inputs
    return [evaluate_rule(rule, result, variables, given) for rule_set in rule_sets for rule in rule_set.rules]


def evaluate_rule(rule: Rule, result: AnalysisResult, variables: dict, given: dict | None = None) -> CheckResult:
    """The verdict of `rule`; `given` is bridge.toml's [rules.inputs] (name: value as written).
    A rule default used in place of a missing input is named in the result's reason."""
    variables, defaults = _with_rule_inputs(rule, variables, given or {})
    check = _evaluate_rule(rule, result, variables)
    if not defaults or check.status == NOT_APPLICABLE:
        return check
    said = f"with the rule's default {', '.join(defaults)} (not given in bridge.toml [rules.inputs])"
    return dataclasses.replace(check, reason=f"{check.reason}; {said}" if check.reason else said, defaults=defaults)


def _with_rule_inputs(rule: Rule, variables: dict, given: dict) -> tuple[dict, tuple[str, ...]]:
    """`variables` with the rule's declared inputs: bridge.toml's value, else the rule's default,
    else Unknown naming the key to give. Also the defaults used, as "NAME = value"."""
    if not rule.inputs:
        return variables, ()
    used = set(rule.limit.names) | (set(rule.requires.names) if rule.requires is not None else set())
    local, defaults = dict(variables), []
    for name, rule_input in rule.inputs.items():
        if name in given:
            try:
                local[name] = rule_input.value_of(given[name])
            except ValueError as exc:
                local[name] = Unknown(f"{rule_input.key}: {exc}")
        elif rule_input.default is not None:
            local[name] = rule_input.default
            if name in used:
                defaults.append(f"{name} = {rule_input.default_text}")
        else:
            what = f" ({rule_input.description})" if rule_input.description else ""
            local[name] = Unknown(f"not given: set {rule_input.key} in bridge.toml{what}")
    return local, tuple(defaults)


class _Stop(Exception):
    """Ends a rule's evaluation early with its CheckResult (NOT APPLICABLE or NOT EVALUATED)."""

    def __init__(self, check: CheckResult):
        super().__init__(check.reason)
        self.check = check


def _evaluate_rule(rule: Rule, result: AnalysisResult, variables: dict) -> CheckResult:
    """The verdict of `rule` on `result`, `variables` holding the rule's own inputs too."""
    try:
        _check_applies(rule, variables)
        limit_for = _limit_reader(rule, variables)
        limit_value = _case_limit(rule, variables, limit_for)
        records, gap = _records(rule, result, limit_value)
        return _decision(rule, records, gap, limit_for, limit_value)
    except _Stop as stop:
        return stop.check


def _check_applies(rule: Rule, variables: dict) -> None:
    """_Stop where the rule does not apply, cannot tell whether it does, or uses an unknown input."""
    for key, allowed in rule.applies_when.items():
        if isinstance(variables[key], Unknown):
            raise _Stop(CheckResult(rule, NOT_EVALUATED, reason=f"cannot tell whether the rule applies: {variables[key].reason}"))
        if variables[key] not in allowed:
            raise _Stop(CheckResult(rule, NOT_APPLICABLE, reason=f"applies when {key} is {' or '.join(allowed)}; here {variables[key]}"))
    used = set(rule.limit.names) | (set(rule.requires.names) if rule.requires is not None else set())
    unknown = [name for name in sorted(used) if isinstance(variables[name], Unknown)]
    if unknown:
        raise _Stop(CheckResult(rule, NOT_EVALUATED, unit=rule.display_unit, reason=f"{unknown[0]} is unknown: {variables[unknown[0]].reason}"))


def _limit_reader(rule: Rule, variables: dict) -> Callable[[Record | None], float]:
    """limit_for(record): the limit in the rule's display unit, the record's context (named
    inputs with a value per record) taking the place of the case's values."""

    def limit_for(record: Record | None) -> float:
        local = variables
        if record is not None and record.context:
            local = dict(variables)
            for name, value in record.context.items():
                local[name] = ureg.Quantity(value, NAMED_INPUTS[name].unit)
        return _finite_in(_quantity(rule.limit.evaluate(local, rule.tables)), rule.display_unit, f"the limit {rule.limit_text!r}")

    return limit_for


def _case_limit(rule: Rule, variables: dict, limit_for: Callable[[Record | None], float]) -> float:
    """The limit at the case's values, once the rule's precondition is met; _Stop otherwise."""
    unit = rule.display_unit
    try:
        limit_value = limit_for(None)
    except _CANNOT_EVALUATE as exc:
        if _precondition_fails(rule, variables):  # the rule's own validity says why its chart ends there
            raise _Stop(CheckResult(rule, NOT_EVALUATED, unit=unit, reason=f"precondition not met: {rule.requires_text}")) from None
        raise _Stop(CheckResult(rule, NOT_EVALUATED, unit=unit, reason=f"the limit cannot be read: {exc}")) from None
    try:
        met = rule.requires is None or rule.requires.evaluate(variables, rule.tables)
    except _CANNOT_EVALUATE as exc:
        raise _Stop(CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=f"the precondition cannot be evaluated: {exc}")) from None
    if not met:
        raise _Stop(CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=f"precondition not met: {rule.requires_text}"))
    return limit_value


def _records(rule: Rule, result: AnalysisResult, limit_value: float) -> tuple[list[Record], str]:
    """The computed values of the rule's quantity and the gap ('' when the analysis was complete);
    _Stop where there are none."""
    gap = ""
    try:
        records = QUANTITIES[rule.quantity].read(result)
    except Incomplete as exc:  # part of what the check needs was not analysed: FAIL or NOT EVALUATED, never PASS
        records, gap = exc.records, str(exc)
    except NotComputed as exc:
        raise _Stop(CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=rule.display_unit, reason=str(exc))) from None
    if not records:
        raise _Stop(CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=rule.display_unit, reason=gap or f"no values of {rule.quantity} were computed"))
    return records, gap


def _decision(rule: Rule, records: list[Record], gap: str, limit_for: Callable[[Record | None], float], limit_value: float) -> CheckResult:
    """PASS or FAIL at the governing record; NOT EVALUATED where a PASS would rest on a gap."""
    quantity, unit = QUANTITIES[rule.quantity], rule.display_unit
    per_record = any(set(r.context) & set(rule.limit.names) for r in records)
    try:
        limits = [limit_for(r) if per_record else limit_value for r in records]
    except _CANNOT_EVALUATE as exc:
        return CheckResult(rule, NOT_EVALUATED, unit=unit, reason=f"the limit cannot be read: {exc}")
    try:
        values = [_finite_in(ureg.Quantity(r.value, quantity.unit), unit, f"the computed {rule.quantity}") for r in records]
    except expressions.ExpressionError as exc:  # a NaN from a failed analysis is no value to pass
        return CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=str(exc))
    utilisations = [_utilisation(rule.comparator, v, lim) for v, lim in zip(values, limits)]
    if per_record:
        k = max(range(len(records)), key=lambda i: utilisations[i])
    else:
        pick = max if rule.statistic == "max" else min
        k = values.index(pick(values))
    value, limit_value, utilisation = values[k], limits[k], utilisations[k]
    status = PASS if all(_COMPARE[rule.comparator](v, lim) for v, lim in zip(values, limits)) else FAIL
    if gap and status == PASS:
        return CheckResult(rule, NOT_EVALUATED, limit=limit_value, unit=unit, reason=gap)
    return CheckResult(rule, status, value, limit_value, unit, utilisation, records[k], reason=f"failed within the analysis done; {gap}" if gap else "")


def _precondition_fails(rule: Rule, variables: dict) -> bool:
    """True where the rule declares a precondition and it is not met (False if it cannot be told)."""
    if rule.requires is None:
        return False
    try:
        return rule.requires.evaluate(variables, rule.tables) is False
    except _CANNOT_EVALUATE:
        return False


def _finite_in(value: pint.Quantity, unit: str, what: str) -> float:
    """The magnitude of `value` in `unit`; DomainError where it is not a finite number (NaN, or
    beyond the float range once converted)."""
    try:
        magnitude = float(value.to(unit).magnitude)
    except OverflowError:
        magnitude = math.inf
    except (pint.errors.PintError, TypeError, ValueError) as exc:  # not reached after the load-time checks
        raise expressions.UnitsError(f"{what} cannot be shown in {unit}: {exc}") from None
    if not math.isfinite(magnitude):
        raise expressions.DomainError(f"{what} is not a finite number ({magnitude})")
    return magnitude


def _utilisation(comparator: str, value: float, limit: float) -> float:
    if comparator in ("<=", "<"):
        return value / limit if limit != 0 else float("inf")
    return limit / value if value != 0 else float("inf")


def _quantity(value) -> pint.Quantity:
    return value if isinstance(value, pint.Quantity) else ureg.Quantity(value)
