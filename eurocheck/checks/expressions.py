"""Safe arithmetic on quantities for rule limits and preconditions (parsed by `ast`, never eval).

Grammar: numbers, quantity literals as strings ('30 Hz'), named inputs (span, n0, ...), the
operators + - * / ** and unary -, comparisons (<, <=, >, >=, ==, !=), `and`/`or`/`not`, the
functions of FUNCTIONS (max, min, abs, sqrt, sin, cos, tan, atan, radians, degrees) and
table(x) for the data tables a rule declares.

Angles: sin, cos and tan take an angle ('70 deg', radians(70)) or a plain number, read in
radians; atan returns an angle in radians; radians(x) and degrees(x) read a plain number as
degrees and radians respectively and convert an angle. sqrt keeps units ('4 m^2' -> 2 m).
A value outside a function's domain, a division by zero or an overflow raises DomainError.

Bounds (so that no expression runs without limit): at most MAX_TEXT characters, MAX_NODES syntax
nodes nested at most MAX_DEPTH deep, integer literals of at most MAX_INTEGER_DIGITS digits, finite
float literals, quoted quantities as eurocheck.units.guard_quantity_text allows. All arithmetic is
in floats, so a power such as 10 ** 10 ** 10 overflows at once (DomainError) instead of being
computed exactly, and every intermediate result must be finite (else DomainError).
"""

from __future__ import annotations

import ast
import functools
import math
import operator
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from eurocheck.units import QuantityError, pint, quantity_from_text, ureg  # pint as units imports it: without Dask

#: Longest expression accepted [characters]; the longest shipped one has about 130.
MAX_TEXT = 500
#: Most syntax nodes in an expression, and deepest nesting of them.
MAX_NODES = 300
MAX_DEPTH = 50
#: Most digits of an integer literal (20 digits: about 1e20).
MAX_INTEGER_DIGITS = 20


class ExpressionError(ValueError):
    """An expression that is malformed or uses names or operations that are not allowed."""


class DomainError(ExpressionError):
    """Values for which an expression has no finite real result (sqrt of a negative number,
    division by zero, overflow): the inputs, not the expression's form, are at fault."""


class UnitsError(ExpressionError):
    """Operands that the operation cannot take ('1 m' + '1 s', a text input in arithmetic)."""


@dataclass(frozen=True)
class Table:
    """A piecewise-linear chart y(x), kept as data: x in `x_unit`, y in `y_unit`."""

    x: np.ndarray
    y: np.ndarray
    x_unit: str
    y_unit: str

    def __call__(self, value: pint.Quantity) -> pint.Quantity:
        x = _as_quantity(value).to(self.x_unit).magnitude
        if not self.x[0] <= x <= self.x[-1]:
            raise OutOfRange(f"{x:g} {self.x_unit} is outside the chart ({self.x[0]:g} to {self.x[-1]:g} {self.x_unit})")
        return ureg.Quantity(float(np.interp(x, self.x, self.y)), self.y_unit)


@dataclass(frozen=True)
class Chart:
    """A family of piecewise-linear curves y(x) at values z (e.g. one per speed), kept as data:
    y(x, z) interpolates each neighbouring curve at x, then linearly in z."""

    z: np.ndarray
    curves: tuple[Table, ...]
    z_unit: str
    y_unit: str

    def __call__(self, x_value: pint.Quantity, z_value: pint.Quantity) -> pint.Quantity:
        z = _as_quantity(z_value).to(self.z_unit).magnitude
        if not self.z[0] - 1e-9 <= z <= self.z[-1] + 1e-9:
            raise OutOfRange(f"{z:g} {self.z_unit} is beyond the curves given ({self.z[0]:g} to {self.z[-1]:g} {self.z_unit})")
        k = int(np.clip(np.searchsorted(self.z, z) - 1, 0, self.z.size - 2))
        lo, hi = self.curves[k](x_value).to(self.y_unit).magnitude, self.curves[k + 1](x_value).to(self.y_unit).magnitude
        share = (z - self.z[k]) / (self.z[k + 1] - self.z[k])
        return ureg.Quantity(float(lo + share * (hi - lo)), self.y_unit)


class OutOfRange(ValueError):
    """A table looked up outside the range its data covers."""


_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv, ast.Pow: operator.pow}
_COMPARE = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge, ast.Eq: operator.eq, ast.NotEq: operator.ne}


def _shown(q: pint.Quantity) -> str:
    """'3 m' for messages (magnitudes are floats inside: '3.0 m' would look like another value)."""
    return f"{q.magnitude:g} {q.units:~P}".strip()


def _as_quantity(value) -> pint.Quantity:
    return value if isinstance(value, pint.Quantity) else ureg.Quantity(value)


def _same_unit(name: str, args) -> list[pint.Quantity]:
    if not args:
        raise ExpressionError(f"{name}() needs at least one argument")
    values = [_as_quantity(a) for a in args]
    for v in values[1:]:
        if v.dimensionality != values[0].dimensionality:
            raise ExpressionError(f"{name}() mixes dimensions: {_shown(values[0])} and {_shown(v)}")
    return values


def _max(*args):
    values = _same_unit("max", args)
    unit = values[0].units
    return max(values, key=lambda q: q.to(unit).magnitude)


def _min(*args):
    values = _same_unit("min", args)
    unit = values[0].units
    return min(values, key=lambda q: q.to(unit).magnitude)


def is_angle(q: pint.Quantity) -> bool:
    """True for a quantity in angle units (deg, rad): pint counts them dimensionless."""
    return q.dimensionless and dict(q.to_root_units().unit_items()) == {"radian": 1}


def _angle_in_radians(name: str, value) -> float:
    q = _as_quantity(value)
    if not q.dimensionless:
        raise ExpressionError(f"{name}() needs an angle such as '70 deg' or a plain number (radians); got {_shown(q)}")
    return _finite_argument(name, float(q.to("rad").magnitude))


def _plain_number(name: str, value) -> float:
    q = _as_quantity(value)
    if not q.dimensionless or is_angle(q):
        raise ExpressionError(f"{name}() needs a plain number (a ratio); got {_shown(q)}")
    return _finite_argument(name, float(q.to("").magnitude))


def _finite_argument(name: str, x: float) -> float:
    if not math.isfinite(x):  # math.sin(inf) would raise a bare "math domain error"
        raise DomainError(f"{name}() of {x}")
    return x


def _trig(name: str, function: Callable[[float], float]):
    def apply(value):
        return ureg.Quantity(function(_angle_in_radians(name, value)))

    return apply


def _tan(value):
    x = _angle_in_radians("tan", value)
    if abs(math.cos(x)) < 1e-12:  # an odd multiple of 90°: floating point would give about 1e16
        raise DomainError(f"tan() of {math.degrees(x):g}°, where it is infinite")
    return ureg.Quantity(math.tan(x))


def _atan(value):
    return ureg.Quantity(math.atan(_plain_number("atan", value)), "rad")


def _radians(value):
    q = _as_quantity(value)
    if is_angle(q):
        return q.to("rad")
    return ureg.Quantity(math.radians(_plain_number("radians", q)), "rad")


def _degrees(value):
    q = _as_quantity(value)
    if is_angle(q):
        return q.to("deg")
    return ureg.Quantity(math.degrees(_plain_number("degrees", q)), "deg")


def _sqrt(value):
    q = _as_quantity(value)
    if q.magnitude < 0:
        raise DomainError(f"sqrt() of the negative value {_shown(q)}")
    return q**0.5


#: The functions an expression may call, each with the number of arguments it takes (None: any).
FUNCTIONS: dict[str, tuple[Callable, int | None]] = {
    "max": (_max, None),
    "min": (_min, None),
    "abs": (lambda x: abs(_as_quantity(x)), 1),
    "sqrt": (_sqrt, 1),
    "sin": (_trig("sin", math.sin), 1),
    "cos": (_trig("cos", math.cos), 1),
    "tan": (_tan, 1),
    "atan": (_atan, 1),
    "radians": (_radians, 1),
    "degrees": (_degrees, 1),
}


def _as_float(value):
    """An input with an integer magnitude (span_count, a [rules.inputs] value '10') as a float,
    so that no power is computed in exact integers."""
    if isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return float(value)
    if isinstance(value, pint.Quantity) and isinstance(value.magnitude, int):
        return ureg.Quantity(float(value.magnitude), value.units)
    return value


def _finite(value, where: str | ast.AST):
    """`value`, refused where it is not a finite real number (inf, nan, complex); `where` is the
    expression's text or the node that computed it (unparsed only for the message)."""
    if isinstance(value, (bool, str)):
        return value
    magnitude = value.magnitude if isinstance(value, pint.Quantity) else value
    if isinstance(magnitude, complex) or not math.isfinite(magnitude):
        text = where if isinstance(where, str) else ast.unparse(where)
        raise DomainError(f"{text!r} has no finite real value here ({magnitude})")
    return value


@dataclass(frozen=True)
class Expression:
    """A parsed expression; `names` and `calls` list what it refers to."""

    text: str
    tree: ast.Expression
    names: frozenset[str]
    calls: frozenset[str]

    def evaluate(self, variables: Mapping[str, object], tables: Mapping[str, Table] | None = None):
        """The value at `variables`. Raises only ExpressionError (DomainError where the values are
        at fault, UnitsError where the operands do not fit) and OutOfRange (a table's range)."""
        try:
            return _finite(_Evaluator(variables, tables or {}).visit(self.tree.body), self.text)
        except (ExpressionError, OutOfRange):
            raise
        except ZeroDivisionError:
            raise DomainError(f"division by zero in {self.text!r}") from None
        except (OverflowError, FloatingPointError):
            raise DomainError(f"a number too large to compute in {self.text!r}") from None
        except RecursionError:  # not reached within MAX_DEPTH; kept so that no traceback escapes
            raise ExpressionError(f"{self.text!r} is nested too deeply") from None
        except pint.errors.DimensionalityError as exc:
            raise UnitsError(f"{self.text!r} mixes dimensions: {exc}") from None
        except (pint.errors.PintError, TypeError, ValueError, AttributeError, ArithmeticError) as exc:
            raise UnitsError(f"{self.text!r} cannot be evaluated: {exc}") from None


def parse(text: str) -> Expression:
    """Parse `text`, rejecting every construct outside the grammar above."""
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError("an expression must be a non-empty string")
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"an expression of {len(text)} characters ({text[:40]!r}...); at most {MAX_TEXT} are read")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"malformed expression {text!r}: {exc.msg}") from None
    except (ValueError, MemoryError, RecursionError):  # the parser's own limits (nesting, integer size)
        raise ExpressionError(f"malformed expression {text!r}: beyond the parser's limits") from None
    _check_size(tree, text)
    names, calls = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.keywords:
                raise ExpressionError(f"only plain calls such as max(a, b) are allowed in {text!r}")
            arity = FUNCTIONS[node.func.id][1] if node.func.id in FUNCTIONS else None
            if arity is not None and len(node.args) != arity:
                raise ExpressionError(f"{node.func.id}() takes {arity} argument{'s' if arity != 1 else ''}, {len(node.args)} given, in {text!r}")
            calls.add(node.func.id)
        elif isinstance(node, ast.Name):
            names.add(node.id)
        elif isinstance(node, ast.Constant):
            _check_constant(node.value, text)
        elif not isinstance(
            node,
            (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Compare, ast.BoolOp, ast.Load, ast.USub, ast.UAdd, ast.Not, ast.And, ast.Or, *_BINARY, *_COMPARE),
        ):
            raise ExpressionError(f"{type(node).__name__} is not allowed in {text!r}")
    return Expression(text.strip(), tree, frozenset(names - calls), frozenset(calls))


def _check_size(tree: ast.AST, text: str) -> None:
    """Refuse more than MAX_NODES nodes or nesting deeper than MAX_DEPTH (walked without
    recursion, so that the check itself cannot overflow the stack)."""
    stack, count = [(tree, 1)], 0
    while stack:
        node, depth = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise ExpressionError(f"{text[:60]!r}... has more than {MAX_NODES} terms and operators; split it or use a table")
        if depth > MAX_DEPTH:
            raise ExpressionError(f"{text[:60]!r}... is nested more than {MAX_DEPTH} levels deep")
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))


def _check_constant(value, text: str) -> None:
    """A number of bounded size, or a quoted quantity that units reads safely."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ExpressionError(f"constant {value!r} is not allowed in {text!r}")
    if isinstance(value, int) and len(str(abs(value))) > MAX_INTEGER_DIGITS:
        raise ExpressionError(f"an integer of {len(str(abs(value)))} digits in {text[:60]!r}; at most {MAX_INTEGER_DIGITS} (write 1e25 for large numbers)")
    if isinstance(value, str):
        try:
            _literal(value)
        except QuantityError as exc:
            raise ExpressionError(f"{value!r} in {text!r} is not a quantity such as '30 Hz': {exc}") from None


@functools.lru_cache(maxsize=512)
def _literal(text: str) -> pint.Quantity:
    """A quoted quantity of an expression (float magnitude), parsed once. '1e400 deg' is read as
    inf: the expression's value, or the function given it, then raises DomainError."""
    return quantity_from_text(text, finite=False)


class _Evaluator(ast.NodeVisitor):
    def __init__(self, variables, tables):
        self.variables = variables
        self.tables = tables

    def visit_Constant(self, node):
        # numbers as floats: a power of Python integers would be computed exactly, however large
        return _literal(node.value) if isinstance(node.value, str) else float(node.value)

    def visit_Name(self, node):
        if node.id not in self.variables:
            raise ExpressionError(f"unknown name {node.id!r}")
        return _as_float(self.variables[node.id])

    def visit_BinOp(self, node):
        left, right = self.visit(node.left), self.visit(node.right)
        if isinstance(node.op, ast.Pow) and _as_quantity(left).magnitude < 0 and not float(_as_quantity(right).to("").magnitude).is_integer():
            raise DomainError(f"{_shown(_as_quantity(left))} to the fractional power {_shown(_as_quantity(right))}")
        return _finite(_BINARY[type(node.op)](left, right), node)

    def visit_UnaryOp(self, node):
        value = self.visit(node.operand)
        if isinstance(node.op, ast.Not):
            return not value
        return -value if isinstance(node.op, ast.USub) else value

    def visit_Compare(self, node):
        left = self.visit(node.left)
        for op, comparator in zip(node.ops, node.comparators):
            right = self.visit(comparator)
            if not _COMPARE[type(op)](left, right):
                return False
            left = right
        return True

    def visit_BoolOp(self, node):
        values = (self.visit(v) for v in node.values)
        return all(values) if isinstance(node.op, ast.And) else any(values)

    def visit_Call(self, node):
        name = node.func.id
        args = [self.visit(a) for a in node.args]
        if name in self.tables:
            table = self.tables[name]
            wanted = 2 if isinstance(table, Chart) else 1
            if not callable(table) or (isinstance(table, (Table, Chart)) and len(args) != wanted):
                raise ExpressionError(f"table {name}() takes {wanted} argument(s)")
            return table(*args)
        if name in FUNCTIONS:
            return _finite(FUNCTIONS[name][0](*args), node)
        raise ExpressionError(f"unknown function {name!r}")

    def generic_visit(self, node):
        raise ExpressionError(f"{type(node).__name__} is not allowed")
