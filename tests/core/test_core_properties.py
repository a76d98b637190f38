"""Property tests: on random smooth trajectories the two approaches agree."""

from __future__ import annotations

import os

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from sympy_reference import SympyTrajectory, T
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.errors import NoUsableSampleError

pytestmark = pytest.mark.usefixtures("kernels_backend")  # the kernels, then their reference

coefficient = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)
frequency = st.floats(0.2, 3.0, allow_nan=False, allow_infinity=False)


@st.composite
def smooth_component(draw):
    """Draw a random sum of sines and a cubic polynomial in t."""
    expr = sum(draw(coefficient) * T**k for k in range(4))
    for _ in range(draw(st.integers(0, 2))):
        expr += draw(coefficient) * sp.sin(draw(frequency) * T + draw(coefficient))
    return expr


smooth_curve = st.lists(smooth_component(), min_size=3, max_size=3)


TINY = 6.37701540013412e-134  # found by hypothesis: curvature far below float64's comfort


@settings(
    max_examples=int(os.environ.get("PROPERTY_EXAMPLES", "25")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(mothership=smooth_curve, rbar=smooth_curve)
@example(mothership=[T**3, T, TINY * T**2 + 0.75 * T], rbar=[sp.Integer(1), 0 * T, 0 * T])
@example(mothership=[0 * T, TINY * T**3, T], rbar=[0 * T, 0 * T, 0 * T])
@example(mothership=[T**3, T, 0.75 * T], rbar=[0 * T, 0 * T, -5.364e-184 * T])
@example(  # found by hypothesis on the numpy reference: R'' so small that m3 / m2^2 overflows
    mothership=[0 * T, 3.4357763333604e-282 * T**2, T], rbar=[0 * T, 0 * T, 0 * T]
)
@example(  # found by hypothesis: 1.6e-4 from an inflection, a 1.2e-9 rounding difference
    mothership=[0 * T, T**3 + sp.sin(0.25 * T + 0.015625), T], rbar=[0 * T, 0 * T, 1 + 0 * T]
)
def test_transport_and_direct_agree_wherever_the_frame_is_defined(mothership, rbar):
    t = np.linspace(-2.0, 2.0, 41)
    try:
        result = analyze(SympyTrajectory(mothership), SympyTrajectory(rbar), t)
    except NoUsableSampleError:  # the only acceptable refusal; any other error fails
        return
    report = result.consistency
    usable = ~np.ma.getmaskarray(result.mav.velocity.direct)[:, 0]
    assert report.velocity.samples == usable.sum()
    # Exact approaches, within 1e-9 plus 10 times the jets' rounding bound (which grows
    # near an inflection: tests/core/test_core_rounding.py shows it is not loose there).
    for agreement in (report.velocity, report.acceleration, report.angular_velocity):
        assert 1e-9 <= agreement.tolerance
        assert agreement.max_rel <= agreement.tolerance
    assert report.orthonormality.passed
    for value in (result.mav.velocity.transport, result.mav.acceleration.direct):
        assert np.isfinite(np.ma.getdata(value)).all()


@pytest.mark.parametrize("exponent", [-300, -160, 0, 160, 300])
def test_norms_and_frames_are_exact_across_the_float_range(exponent):
    from unsteady_frames.core import vec
    from unsteady_frames.core.kinematics.frenet_reference import frenet_state

    scale = 10.0**exponent
    d1 = np.array([[3.0, 4.0, 0.0], [0.0, 1.0, 1.0]]) * scale
    d2 = np.array([[0.0, 0.0, 2.0], [-1.0, 0.0, 0.0]]) * scale
    d3 = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]) * scale
    assert np.allclose(vec.norm(d1) / scale, [5.0, np.sqrt(2.0)], rtol=1e-15)
    state = frenet_state(d1, d2, d3)
    assert np.allclose(state.tangent, [[0.6, 0.8, 0.0], [0.0, 2**-0.5, 2**-0.5]], rtol=1e-15)
    assert np.allclose(state.curvature * scale, [2.0 / 25.0, 0.5], rtol=1e-14)
    assert np.all(np.isfinite(state.torsion))
