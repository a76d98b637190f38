"""The safe expression parser and the expression trajectory."""

from __future__ import annotations

import ast
import warnings
from collections.abc import Callable, Sequence

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from unsteady_frames.core.errors import ExpressionError
from unsteady_frames.core.expressions.grammar import DEFAULT_LIMITS, T_SYMBOL, ExpressionLimits
from unsteady_frames.core.expressions.parser import parse_expression
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.trajectory import Trajectory

t = T_SYMBOL

# Closed forms below are evaluated with different (but exact) formulas than the
# lambdified derivatives; both are a few float operations, so they agree to a
# few ulps: 1e-12 relative leaves a wide margin and still catches any wrong term.
RTOL = 1e-12


def rejected(text: str, parameters: dict[str, float] | None = None) -> ExpressionError:
    with pytest.raises(ExpressionError) as info:
        parse_expression(text, parameters)
    return info.value


# ---------------------------------------------------------------- accepted forms


def test_integer_and_fraction_literals_stay_exact() -> None:
    assert parse_expression("42") == sympy.Integer(42)
    assert parse_expression("1/3") == sympy.Rational(1, 3)
    assert parse_expression("t/2") == t * sympy.Rational(1, 2)


def test_float_and_scientific_literals_are_floats() -> None:
    assert float(parse_expression("2.5e-3")) == 2.5e-3
    assert float(parse_expression("1E3")) == 1000.0
    assert float(parse_expression("0.1")) == 0.1


def test_caret_is_a_power_with_the_precedence_of_double_star() -> None:
    assert parse_expression("2*t^2+1") == 2 * t**2 + 1
    assert parse_expression("-t^2") == -(t**2)
    assert parse_expression("t^-1") == 1 / t
    assert parse_expression("t^(2^3)") == t**8
    assert parse_expression("(t^2)^3") == t**6


def test_double_star_chain_keeps_python_meaning() -> None:
    assert parse_expression("2**3**2") == 512


def test_unparenthesised_caret_chain_is_rejected_as_ambiguous() -> None:
    error = rejected("t^2^3")
    assert "ambiguous" in error.message
    assert error.column == 4


def test_parameters_are_substituted_and_ints_kept_exact() -> None:
    expression = parse_expression("a*t + w", {"a": 2, "w": 0.5})
    assert expression.coeff(t) == sympy.Integer(2)
    assert float(expression - 2 * t) == 0.5


def test_constants_pi_and_e() -> None:
    assert parse_expression("pi") == sympy.pi
    assert parse_expression("e + E") == 2 * sympy.E


def test_leading_whitespace_comments_and_line_breaks_in_parentheses() -> None:
    assert parse_expression("  t") == t
    assert parse_expression("(t +\n 1)  # offset") == t + 1


POINTS = np.array([-0.7, -0.2, 0.3, 0.9])
POSITIVE = np.array([0.2, 0.9, 1.7, 3.5])
ABOVE_ONE = np.array([1.1, 1.7, 3.5, 12.0])

FUNCTIONS = [
    ("sin(t)", np.sin, POINTS),
    ("cos(t)", np.cos, POINTS),
    ("tan(t)", np.tan, POINTS),
    ("sec(t)", lambda x: 1 / np.cos(x), POINTS),
    ("csc(t)", lambda x: 1 / np.sin(x), POINTS),
    ("cot(t)", lambda x: 1 / np.tan(x), POINTS),
    ("asin(t)", np.arcsin, POINTS),
    ("acos(t)", np.arccos, POINTS),
    ("atan(t)", np.arctan, POINTS),
    ("atan2(t, 2)", lambda x: np.arctan2(x, 2), POINTS),
    ("atan2(-1, t)", lambda x: np.arctan2(-1, x), POINTS),
    ("sinh(t)", np.sinh, POINTS),
    ("cosh(t)", np.cosh, POINTS),
    ("tanh(t)", np.tanh, POINTS),
    ("asinh(t)", np.arcsinh, POINTS),
    ("acosh(t)", np.arccosh, ABOVE_ONE),
    ("atanh(t)", np.arctanh, POINTS),
    ("exp(t)", np.exp, POINTS),
    ("log(t)", np.log, POSITIVE),
    ("log(t, 3)", lambda x: np.log(x) / np.log(3), POSITIVE),
    ("log10(t)", np.log10, POSITIVE),
    ("log2(t)", np.log2, POSITIVE),
    ("sqrt(t)", np.sqrt, POSITIVE),
    ("cbrt(t)", np.cbrt, POINTS),
    ("abs(t)", np.abs, POINTS),
    ("hypot(t, 2)", lambda x: np.hypot(x, 2), POINTS),
    ("pow(t, 3)", lambda x: x**3, POINTS),
    ("t^2.5", lambda x: x**2.5, POSITIVE),
]


@pytest.mark.parametrize(("text", "reference", "points"), FUNCTIONS)
def test_every_allowed_function_matches_numpy(
    text: str, reference: Callable[[np.ndarray], np.ndarray], points: np.ndarray
) -> None:
    function = sympy.lambdify(t, parse_expression(text), modules="numpy")
    np.testing.assert_allclose(function(points), reference(points), rtol=RTOL, atol=0)


# ---------------------------------------------------------------- rejected forms

REJECTED = [
    ("t.real", r"attribute access \(\.real\) is not allowed", 2),
    ("(t).real", r"attribute access \(\.real\) is not allowed", 4),
    ("sinn(t)", r"unknown function 'sinn'; did you mean 'sin'\?", 1),
    ("t + foo(t)", r"^unknown function 'foo' at column", 5),
    ("ln(t)", r"unknown function 'ln'; did you mean 'log'\?", 1),
    ("sign(t)", r"sign is not allowed: it is not smooth", 1),
    ("2*max(t, 1)", r"max is not allowed: it is not smooth", 3),
    ("__import__('os')", r"'__import__' is not allowed", 1),
    ("t.__class__", r"attribute access \(\.__class__\) is not allowed", 2),
    ("(t + 1)(2)", r"only a function name can be called", 2),
    ("t(2)", r"'t' is not a function; use '\*' to multiply", 1),
    ("sin + 1", r"'sin' is a function; call it as sin\(\.\.\.\)", 1),
    ("1 + (lambda: t)", r"lambda is not allowed", 6),
    ("[t for t in (1, 2)]", r"comprehensions are not allowed", 1),
    ("t + 'a'", r"strings are not allowed", 5),
    ("b'1'", r"strings are not allowed", 1),
    ("f'{t}'", r"f-strings are not allowed", 1),
    ("[t]", r"lists are not allowed", 1),
    ("t, 1", r"tuples are not allowed", 1),
    ("{1: t}", r"dicts are not allowed", 1),
    ("{t}", r"sets are not allowed", 1),
    ("t[0]", r"subscripts \(x\[\.\.\.\]\) are not allowed", 1),
    ("t < 1", r"comparisons are not allowed", 1),
    ("t or 1", r"boolean operators \(and, or\) are not allowed", 1),
    ("t if t else 1", r"conditional expressions .* are not allowed", 1),
    ("(y := t)", r"assignments \(:=\) are not allowed", 2),
    ("sin(*t)", r"starred arguments \(\*x\) are not allowed", 5),
    ("True", r"True is not allowed", 1),
    ("t % 2", r"operator '%' is not allowed", 3),
    ("t // 2", r"operator '//' is not allowed", 3),
    ("~t", r"operator '~' is not allowed", 1),
    ("2 + 1j", r"complex numbers \(1j\) are not allowed", 5),
    ("x + 1", r"^unknown name 'x'; the variable is 't' at column", 1),
    ("sin(x=t)", r"keyword arguments are not allowed \(x=\.\.\.\)", 5),
    ("sin(t, 2)", r"^sin takes 1 argument, got 2 at column", 1),
    ("atan2(t)", r"^atan2 takes 2 arguments, got 1 at column", 1),
    ("t + log(t, 2, 3)", r"^log takes 1 or 2 arguments, got 3 at column", 5),
    ("t**100000", r"exponent 100000 is too large \(at most 64\)", 4),
    ("2**2**2**2**2", r"exponent 65536 is too large \(at most 64\)", 4),
    ("pow(t, 65)", r"exponent 65 is too large \(at most 64\)", 8),
    ("(t^8)^16", r"exponent 128 of the merged power is too large", 1),
    ("(2**64)**64", r"\(2\*\*64\)\*\*64 is out of range \(about 10\^1233\)", 1),
    ("1e13*t", r"number 1e13 is too large \(at most 1e\+12\)", 1),
    ("1e999", r"number 1e999 is too large", 1),
    ("t/0", r"division by zero", 2),
    ("t + log(0)", r"log\(0\) is undefined or not real", 5),
    ("sqrt(-1)*t", r"sqrt\(-1\) is undefined or not real", 1),
    ("-" * 41 + "t", r"nested too deeply \(more than 40 levels\)", 41),
    ("sin(" * 41 + "t" + ")" * 41, r"nested too deeply \(more than 40 levels\)", 161),
    ("(" * 300 + "t" + ")" * 300, r"syntax error: too many nested parentheses", 201),
    ("(" * 500 + "t" + ")" * 500, r"too long \(1001 characters, at most 1000\)", 1001),
    ("+".join(["t"] * 201), r"too large \(401 numbers, names and operations; at most 400\)", 1),
    ("", r"expression is empty", 1),
    (" \t\n", r"expression is empty", 1),
    ("t\x00", r"NUL character", 2),
    ("t+", r"syntax error: the expression is incomplete", 3),
    ("t^2 + x", r"unknown name 'x'", 7),
    ("  x", r"unknown name 'x'", 3),
    ("(t +\n x)", r"unknown name 'x'", 7),
]


@pytest.mark.parametrize(("text", "message", "column"), REJECTED)
def test_rejected_form_has_its_message_and_column(text: str, message: str, column: int) -> None:
    with pytest.raises(ExpressionError, match=message) as info:
        parse_expression(text)
    assert info.value.column == column
    assert info.value.component is None


def test_unknown_function_is_rejected_with_its_position() -> None:
    with pytest.raises(ExpressionError, match=r"unknown function 'sinn'; did you mean 'sin'\?"):
        parse_expression("t*sinn(t)")
    assert rejected("t*sinn(t)").column == 3


def test_unknown_name_lists_the_parameters_and_suggests_one() -> None:
    error = rejected("2*omegaa", {"omega": 1.0, "a": 2})
    assert error.message == (
        "unknown name 'omegaa'; the variable is 't', the parameters are a, omega; "
        "did you mean 'omega'?"
    )
    assert error.column == 3


@pytest.mark.parametrize("text", ["t +* 2", "sin(t", "3x", "t $ 1"])
def test_syntax_error_is_reported_where_python_reports_it(text: str) -> None:
    with pytest.raises(SyntaxError) as python:
        ast.parse(text, mode="eval")
    error = rejected(text)
    assert error.message == f"syntax error: {python.value.msg}"
    assert error.column == python.value.offset


def test_columns_count_characters_not_bytes() -> None:
    error = rejected("ééé + x", {"ééé": 1})
    assert error.column == 7


def test_text_longer_than_a_custom_limit_is_rejected() -> None:
    limits = ExpressionLimits(max_length=10)
    with pytest.raises(ExpressionError, match="too long") as info:
        parse_expression("t + t + t + t", limits=limits)
    assert info.value.column == 11


def test_long_sums_are_not_deep() -> None:
    text = " + ".join(f"{k}*t^{k % 5}" for k in range(60))
    assert parse_expression(text).is_polynomial(t)


def test_nested_cbrt_keeps_the_tree_linear() -> None:
    expression = parse_expression("cbrt(" * 39 + "t" + ")" * 39)
    assert sympy.count_ops(expression) == 39


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.sampled_from([*"t1e.+-*/^(),x_ ", "sin", "log", "**", "pi", "1j", "__"]), max_size=30
    ).map("".join)
)
def test_any_text_gives_an_expression_or_a_positioned_error(text: str) -> None:
    try:
        expression = parse_expression(text)
    except ExpressionError as error:
        offset = error.offset
    else:
        assert expression.free_symbols <= {t}
        return
    assert offset is not None
    assert 0 <= offset <= len(text)


@pytest.mark.parametrize(
    ("parameters", "message"),
    [
        ({"t": 1}, r"parameter 't' would shadow the variable t"),
        ({"sin": 1}, r"parameter 'sin' would shadow the function sin"),
        ({"pi": 3}, r"parameter 'pi' would shadow the constant pi"),
        ({"a b": 1}, r"parameter name 'a b' is not an identifier"),
        ({"lambda": 1}, r"parameter name 'lambda' is not an identifier"),
        ({"__x": 1}, r"parameter name '__x' is not allowed"),
        ({"a": float("nan")}, r"parameter 'a' must be finite, got nan"),
        ({"a": float("inf")}, r"parameter 'a' must be finite, got inf"),
        ({"a": True}, r"parameter 'a' must be a real number, got bool"),
        ({"a": "1"}, r"parameter 'a' must be a real number, got str"),
    ],
)
def test_bad_parameter_is_rejected_without_position(
    parameters: dict[str, float], message: str
) -> None:
    with pytest.raises(ExpressionError, match=message) as info:
        parse_expression("t", parameters)
    assert info.value.offset is None


def test_default_limits() -> None:
    assert DEFAULT_LIMITS == ExpressionLimits(
        max_length=1000, max_depth=40, max_nodes=400, max_literal=1e12, max_power=64
    )


# ---------------------------------------------------------------- expression trajectory

TIMES = np.array([0.3, 1.1, 2.7, 4.0, 5.9])


def report_mothership_derivatives(s: np.ndarray) -> np.ndarray:
    """d^k/dt^k of (t cos t, t sin 2t, t), k = 0..4, written out by hand: (5, N, 3)."""
    c, si, c2, s2 = np.cos(s), np.sin(s), np.cos(2 * s), np.sin(2 * s)
    zero, one = np.zeros_like(s), np.ones_like(s)
    x = [s * c, c - s * si, -2 * si - s * c, -3 * c + s * si, 4 * si + s * c]
    y = [
        s * s2,
        s2 + 2 * s * c2,
        4 * c2 - 4 * s * s2,
        -12 * s2 - 8 * s * c2,
        -32 * c2 + 16 * s * s2,
    ]
    z = [s, one, zero, zero, zero]
    return np.stack([np.stack(k, axis=-1) for k in zip(x, y, z, strict=True)])


def test_derivatives_of_the_report_mothership_match_closed_forms() -> None:
    trajectory = compile_trajectory(("t*cos(t)", "t*sin(2*t)", "t"))
    values = trajectory.derivatives(TIMES, 4)
    assert values.dtype == np.float64
    assert values.shape == (5, TIMES.size, 3)
    np.testing.assert_allclose(values, report_mothership_derivatives(TIMES), rtol=RTOL, atol=0)


def test_derivatives_of_a_parameterised_helix_match_closed_forms() -> None:
    a, w, b = 2.0, 3, 0.5
    trajectory = compile_trajectory(("a*cos(w*t)", "a*sin(w*t)", "b*t"), {"a": a, "w": w, "b": b})
    values = trajectory.derivatives(TIMES, 4)
    for k in range(5):
        phase = w * TIMES + k * np.pi / 2  # d^k cos(wt) = w^k cos(wt + k pi/2)
        np.testing.assert_allclose(values[k, :, 0], a * w**k * np.cos(phase), rtol=RTOL)
        np.testing.assert_allclose(values[k, :, 1], a * w**k * np.sin(phase), rtol=RTOL)
    np.testing.assert_array_equal(values[1:, :, 2], [[b] * TIMES.size] + [[0.0] * TIMES.size] * 3)


def test_trajectory_implements_the_protocol() -> None:
    trajectory = compile_trajectory(("t", "t^2", "t^3"))
    assert isinstance(trajectory, Trajectory)
    assert trajectory.time_range is None
    assert trajectory.components == ("t", "t^2", "t^3")
    assert trajectory.expressions == (t, t**2, t**3)
    assert trajectory.max_order == 4


def test_constant_component_is_broadcast_to_the_grid() -> None:
    times = np.linspace(0.0, 1.0, 7)
    values = compile_trajectory(("1", "t", "0")).derivatives(times, 4)
    assert values.shape == (5, 7, 3)
    np.testing.assert_array_equal(values[0, :, 0], np.ones(7))
    np.testing.assert_array_equal(values[1:, :, 0], np.zeros((4, 7)))
    np.testing.assert_array_equal(values[2:, :, 1], np.zeros((3, 7)))


def test_empty_grid_gives_empty_samples() -> None:
    assert compile_trajectory(("1", "t", "t")).derivatives(np.array([]), 2).shape == (3, 0, 3)


def test_order_above_max_order_is_a_value_error() -> None:
    trajectory = compile_trajectory(("t", "t", "t"), max_order=2)
    assert trajectory.derivatives(TIMES, 2).shape == (3, TIMES.size, 3)
    with pytest.raises(ValueError, match="between 0 and 2, got 3"):
        trajectory.derivatives(TIMES, 3)


def test_time_grid_must_be_one_dimensional() -> None:
    with pytest.raises(ValueError, match=r"shape \(N,\)"):
        compile_trajectory(("t", "t", "t")).derivatives(np.zeros((2, 2)), 0)


def test_cache_returns_the_same_object_for_equal_inputs() -> None:
    first = compile_trajectory(("t", "a*t", "b"), {"a": 1.5, "b": 2})
    assert compile_trajectory(["t", "a*t", "b"], {"b": 2, "a": 1.5}) is first
    assert compile_trajectory(("t", "a*t", "b"), {"a": 1.5, "b": 2.0}) is not first


def test_errors_from_compile_trajectory_carry_the_component_index() -> None:
    with pytest.raises(ExpressionError, match="unknown function 'sinn'") as info:
        compile_trajectory(("t", "t", "2*sinn(t)"))
    assert info.value.component == 2
    assert info.value.column == 3


@pytest.mark.parametrize(
    ("components", "message"),
    [(("t", "t"), "expected 3 component expressions, got 2"), ("ttt", "got one string")],
)
def test_components_must_be_three_texts(components: Sequence[str], message: str) -> None:
    with pytest.raises(ExpressionError, match=message):
        compile_trajectory(components)


def test_symbolic_blow_up_is_refused() -> None:
    small = ExpressionLimits(max_derivative_ops=200)
    product = "*".join(f"sin({k}*t)" for k in range(1, 6))
    with pytest.raises(ExpressionError, match="too complex to differentiate") as info:
        compile_trajectory(("t", product, "t"), limits=small)
    assert info.value.component == 1


def test_symbolic_blow_up_is_refused_before_it_takes_long() -> None:
    product = "*".join(f"sin({k}*t)" for k in range(1, 61))  # 4th derivative: ~1e6 terms
    with pytest.raises(ExpressionError, match="too complex to differentiate"):
        compile_trajectory((product, "t", "t"))


def test_abs_derivatives_are_numbers_and_nan_at_the_kink() -> None:
    values = compile_trajectory(("abs(t - 1)", "abs(log(t))", "t")).derivatives(
        np.array([0.5, 1.0, np.e]), 3
    )
    np.testing.assert_array_equal(values[0, :, 0], [0.5, 0.0, np.e - 1])
    np.testing.assert_array_equal(values[1, [0, 2], 0], [-1.0, 1.0])
    assert np.isnan(values[2:, 1, 0]).all()
    np.testing.assert_allclose(values[1, 2, 1], 1 / np.e, rtol=RTOL)
    np.testing.assert_allclose(values[2, 2, 1], -1 / np.e**2, rtol=RTOL)
    assert np.isnan(values[1:, 1, 1]).all()


def test_cbrt_is_the_real_cube_root_with_its_derivative() -> None:
    values = compile_trajectory(("cbrt(t)", "t", "t")).derivatives(np.array([-8.0, 27.0]), 1)
    np.testing.assert_allclose(values[0, :, 0], [-2.0, 3.0], rtol=RTOL)
    np.testing.assert_allclose(values[1, :, 0], [1 / 12, 1 / 27], rtol=RTOL)


def test_non_finite_values_are_returned_without_warnings() -> None:
    trajectory = compile_trajectory(("log(t)", "1/t", "t"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = trajectory.derivatives(np.array([0.0, 1.0]), 1)
    assert values[0, 0, 0] == -np.inf
    assert values[0, 0, 1] == np.inf
    np.testing.assert_array_equal(values[:, 1, :2], [[0.0, 1.0], [1.0, -1.0]])


def test_constant_too_large_for_a_float_is_rejected_at_compile_time() -> None:
    text = "1000000000000*" * 30 + "t"  # an exact integer of 361 digits
    with pytest.raises(ExpressionError, match="cannot be evaluated numerically") as info:
        compile_trajectory(("t", text, "t"))
    assert info.value.component == 1
