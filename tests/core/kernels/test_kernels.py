"""The compiled kernels agree with their numpy reference to rounding, degenerate samples included.

Both sides run :mod:`unsteady_frames.core.kinematics.steps`, once on each backend: the
reference compared here is the very code the numpy fallback runs.
Inputs are derivative stacks like those :func:`unsteady_frames.core.pipeline.inputs.evaluate`
makes:
random samples mixed with straight legs, stops, near stops, inflections,
near-collinear derivatives at the threshold, Euler singularities and
non-finite samples, at scales from 1e-200 to 1e200.  The kernels take stacks
of any derivatives (they need not be consistent), so the random ones are
drawn directly.  Masks must agree exactly; values to rounding; every output
is finite, and 0 where its mask is False.
"""

from __future__ import annotations

import dataclasses
import importlib
import pkgutil
import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from unsteady_frames.core import kernels, kinematics
from unsteady_frames.core.kinematics import frenet_reference, steps
from unsteady_frames.core.kinematics.arrays import (
    CurveArrays,
    DirectArrays,
    EulerArrays,
    MotionArrays,
    PathInputs,
    TransportArrays,
)
from unsteady_frames.core.trajectory import FloatArray

pytestmark = pytest.mark.skipif(not kernels.NUMBA_AVAILABLE, reason="numba is not installed")

KINDS = (
    "regular",
    "straight",
    "stop",
    "near_stop",
    "inflection",
    "near_collinear",
    "euler",
    "near_euler",
    "not_finite",
)


def _sample(rng: np.random.Generator, kind: str, orders: int) -> FloatArray:
    """One sample's derivatives X .. X^(orders - 1), shape (orders, 3), unit scale."""
    d = rng.normal(size=(orders, 3))
    if kind == "straight":
        d[2] = rng.normal() * d[1]
    elif kind == "stop":
        d[1] = 0.0
    elif kind == "near_stop":
        d[1] *= 10.0 ** rng.uniform(-9, -5)
    elif kind == "inflection":
        d[2] = 0.0 if rng.random() < 0.5 else 1e-9 * d[2]
    elif kind == "near_collinear":  # the sine of the angle between X' and X'' near 1e-3
        perpendicular = np.cross(d[1], rng.normal(size=3))
        d[2] = d[1] + rng.uniform(0.5e-3, 2e-3) * np.linalg.norm(d[1]) * perpendicular / (
            np.linalg.norm(perpendicular)
        )
    elif kind == "euler":  # B parallel to k
        d[1:3, 2] = 0.0
    elif kind == "near_euler":
        d[1:3, 2] *= 10.0 ** rng.uniform(-5, -2)
    return d


@dataclasses.dataclass
class Inputs:
    """One draw of kernel inputs: both bodies' derivative stacks, masks and steps."""

    mothership: FloatArray
    mothership_finite: np.ndarray
    mav_relative: FloatArray
    mav_relative_finite: np.ndarray
    dt: FloatArray


def _stack(
    rng: np.random.Generator, kinds: list[str], orders: int, length: float, time: float
) -> tuple[FloatArray, np.ndarray]:
    """Draw derivatives (orders, N, 3) with X^(k) of magnitude ``length / time**k``."""
    d = np.stack([_sample(rng, kind, orders) for kind in kinds], axis=1)
    d *= np.array([length / time**k for k in range(orders)])[:, None, None]
    finite = np.array([kind != "not_finite" for kind in kinds])
    d[:, ~finite] = 0.0
    return d, finite


@st.composite
def inputs(draw: st.DrawFn) -> Inputs:
    """Draw kernel inputs: up to 40 samples of mixed kinds at one length and time scale."""
    n = draw(st.integers(1, 40))
    seed = draw(st.integers(0, 2**32 - 1))
    ms_kinds = draw(st.lists(st.sampled_from(KINDS), min_size=n, max_size=n))
    rb_kinds = draw(st.lists(st.sampled_from(KINDS), min_size=n, max_size=n))
    length = 10.0 ** draw(st.integers(-200, 200))
    time = 10.0 ** draw(st.integers(-20, 20))
    rng = np.random.default_rng(seed)
    ms, ms_finite = _stack(rng, ms_kinds, 5, length, time)
    rb, rb_finite = _stack(rng, rb_kinds, 4, length * draw(st.sampled_from([1e-6, 1.0, 1e6])), time)
    dt = time * 10.0 ** rng.uniform(-4, -1, size=n)
    if n == 1:
        dt[:] = 0.0
    return Inputs(ms, ms_finite, rb, rb_finite, dt)


@dataclasses.dataclass
class Outputs:
    """Every kernel's outputs on one input."""

    ms_scaled: bool
    rb_scaled: bool
    mothership: CurveArrays
    mav_relative: CurveArrays
    transport: TransportArrays
    direct: DirectArrays
    euler: EulerArrays
    motion_transport: MotionArrays
    motion_direct: MotionArrays

    def groups(self) -> dict[str, Any]:
        """Return the output groups by name."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)[2:]}


def _run(backend: str, x: Inputs) -> Outputs:
    """Every step on ``x`` on the ``backend`` (``numba``: the kernels, ``numpy``: the reference)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(kernels.BACKEND_VARIABLE, backend)
        assert kernels.backend() == backend
        return _run_steps(x)


def _run_steps(x: Inputs) -> Outputs:
    """Every step of :mod:`unsteady_frames.core.kinematics.steps` on ``x``."""
    m = steps
    n = x.dt.size
    out = Outputs(
        m.needs_scaling(x.mothership, 1, 4),
        m.needs_scaling(x.mav_relative, 1, 3),
        CurveArrays.allocate(n),
        CurveArrays.allocate(n),
        TransportArrays.allocate(n),
        DirectArrays.allocate(n),
        EulerArrays.allocate(n),
        MotionArrays.allocate(n),
        MotionArrays.allocate(n),
    )
    m.curve(x.mothership, x.dt, x.mothership_finite, out.ms_scaled, out.mothership)
    m.curve(x.mav_relative, x.dt, x.mav_relative_finite, out.rb_scaled, out.mav_relative)
    frame = out.mothership.curved
    shared = PathInputs(x.mothership, x.mav_relative, frame, x.mav_relative_finite, out.ms_scaled)
    m.transport(shared, out.transport)
    m.direct(shared, out.direct)
    m.euler(out.direct.frame_q, out.direct.frame_q_rate, frame, out.euler)
    usable = frame & x.mav_relative_finite
    transport, direct = out.transport, out.direct
    m.motion(transport.velocity_gs, transport.acceleration_gs, usable, x.dt, out.motion_transport)
    m.motion(direct.velocity_gs, direct.acceleration_gs, usable, x.dt, out.motion_direct)
    return out


def _row_scale(values: FloatArray) -> FloatArray:
    """Per-sample magnitude of an output, shape (N,)."""
    flat = np.abs(values.reshape(values.shape[0], -1))
    return np.asarray(flat.max(axis=1, initial=0.0))


def _compare(kernel: Outputs, ref: Outputs) -> None:
    assert kernel.ms_scaled == ref.ms_scaled
    assert kernel.rb_scaled == ref.rb_scaled
    euler = ref.euler
    euler_rates = np.abs(euler.phi_rate) + np.abs(euler.theta_rate) + np.abs(euler.psi_rate)
    for group, k_out in kernel.groups().items():
        r_out = ref.groups()[group]
        for f in dataclasses.fields(k_out):
            a, b = getattr(k_out, f.name), getattr(r_out, f.name)
            where = f"{group}.{f.name}"
            if a.dtype == np.bool_:
                np.testing.assert_array_equal(a, b, err_msg=where)
                continue
            assert np.isfinite(a).all(), where
            assert np.isfinite(b).all(), where
            scale = _row_scale(b)
            if group == "euler" and f.name.startswith("angular_velocity"):
                # sin(psi), cos(psi) and cos(theta) differ in the last bit: times the rates
                scale = np.maximum(scale, euler_rates)
            error = _row_scale(a - b)
            bad = error > 1e-13 * scale
            assert not bad.any(), (where, np.flatnonzero(bad), a[bad], b[bad])


@settings(max_examples=80, deadline=None)
@given(inputs())
def test_kernels_agree_with_the_numpy_reference(x: Inputs) -> None:
    """Check masks equal and values to rounding, every output finite."""
    _compare(_run("numba", x), _run("numpy", x))


def _zero_where_masked(out: Any, masks: dict[str, np.ndarray]) -> None:
    for name, mask in masks.items():
        values = getattr(out, name)
        assert not values[~mask].any(), name


@settings(max_examples=30, deadline=None)
@given(inputs())
def test_kernel_outputs_are_zero_where_undefined(x: Inputs) -> None:
    """Check that nothing is left but 0 where a mask is False."""
    out = _run("numba", x)
    ms = out.mothership
    _zero_where_masked(
        ms,
        {
            "speed": x.mothership_finite,
            "tangential_acceleration": ms.moving,
            "curvature": ms.moving,
            "tangent": ms.moving,
            "torsion": ms.curved,
            "normal": ms.curved,
            "binormal": ms.curved,
        },
    )
    usable = ms.curved & x.mav_relative_finite
    _zero_where_masked(
        out.transport,
        {"omega_gs": ms.curved, "alpha_gs": ms.curved, "velocity_gs": usable},
    )
    _zero_where_masked(out.direct, {"acceleration_gs": usable, "frame_q_rate": ms.curved})
    assert not (out.euler.regular & ~ms.curved).any()
    _zero_where_masked(out.euler, {"theta": ms.curved, "psi_rate": out.euler.regular})
    _zero_where_masked(out.motion_direct, {"speed": usable, "normal_acceleration": usable})


def test_report_example_kernels_equal_reference_closely() -> None:
    """On the report's example every output agrees to 1e-14 of its scale."""
    from unsteady_frames.core.examples import (
        REPORT_MAV,
        REPORT_MOTHERSHIP,
        REPORT_TIME_START,
        REPORT_TIME_STOP,
    )
    from unsteady_frames.core.expressions.trajectory import compile_trajectory
    from unsteady_frames.core.pipeline.inputs import evaluate as _evaluate
    from unsteady_frames.core.thresholds import local_step

    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 100)
    ms, ms_finite = _evaluate(compile_trajectory(REPORT_MOTHERSHIP), t, 4)
    rb, rb_finite = _evaluate(compile_trajectory(REPORT_MAV), t, 3)
    x = Inputs(ms, ms_finite, rb, rb_finite, local_step(t))
    kernel, ref = _run("numba", x), _run("numpy", x)
    _compare(kernel, ref)
    assert kernel.mothership.curved.all()
    assert kernel.euler.regular.all()


def test_backend_switch(monkeypatch: pytest.MonkeyPatch) -> None:
    """``UNSTEADY_FRAMES_KERNELS=numpy``, or numba missing, runs the numpy reference."""
    calls: list[str] = []
    original = frenet_reference.curve_step

    def spy(*args: object) -> None:
        calls.append("reference")
        original(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(frenet_reference, "curve_step", spy)
    d = np.zeros((4, 2, 3))
    d[1, :, 0] = 1.0
    d[2, :, 1] = 1.0
    args = (d, np.full(2, 0.1), np.ones(2, dtype=bool), False, CurveArrays.allocate(2))
    monkeypatch.delenv(kernels.BACKEND_VARIABLE, raising=False)  # the default, whatever the run's
    assert kernels.backend() == "numba"

    steps.curve(*args)
    assert calls == []
    monkeypatch.setenv(kernels.BACKEND_VARIABLE, "numpy")
    assert kernels.backend() == "numpy"
    steps.curve(*args)
    assert calls == ["reference"]
    monkeypatch.delenv(kernels.BACKEND_VARIABLE)
    monkeypatch.setattr(kernels, "NUMBA_AVAILABLE", False)
    assert kernels.backend() == "numpy"
    steps.curve(*args)
    assert calls == ["reference", "reference"]


def test_without_numba_the_reference_runs() -> None:
    """With numba unimportable the kernels package imports and its steps run."""
    code = (
        "import sys\n"
        "sys.modules['numba'] = None\n"  # import numba raises ImportError
        "import numpy as np\n"
        "from unsteady_frames.core import kernels\n"
        "from unsteady_frames.core.kinematics import steps\n"
        "from unsteady_frames.core.kinematics.arrays import CurveArrays\n"
        "assert not kernels.NUMBA_AVAILABLE and kernels.backend() == 'numpy'\n"
        "d = np.zeros((4, 1, 3)); d[1, 0, 0] = 1.0; d[2, 0, 1] = 2.0\n"
        "out = CurveArrays.allocate(1)\n"
        "steps.curve(d, np.zeros(1), np.ones(1, bool), False, out)\n"
        "assert out.curved.all() and out.curvature[0] == 2.0, out\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_frenet_chunk_writes_every_series_and_mask(
    monkeypatch: pytest.MonkeyPatch, backend: str
) -> None:
    """The Frenet chunk fills every catalogue series and mask it is given, on either backend.

    A store reused across chunks keeps nothing of the last one; a series added to
    the catalogue but not to :mod:`unsteady_frames.core.pipeline.frenet_chunk` fails here.
    """
    from unsteady_frames.core.pipeline.frenet_chunk import run_chunk

    monkeypatch.setenv(kernels.BACKEND_VARIABLE, backend)
    from unsteady_frames.core.examples import REPORT_MAV
    from unsteady_frames.core.expressions.trajectory import compile_trajectory
    from unsteady_frames.core.series_store import SeriesStore
    from unsteady_frames.core.thresholds import local_step

    t = np.linspace(-1.0, 1.0, 65)
    store = SeriesStore(t.size)
    for array in store.arrays.values():
        array.fill(np.nan)
    for mask in store.masks.values():
        mask.fill(True)
    mothership = compile_trajectory(["t", "t**3", "0"])  # an inflection at t = 0
    run_chunk((mothership, compile_trajectory(REPORT_MAV)), t, local_step(t), store)

    for name, array in store.arrays.items():
        assert np.isfinite(array).all(), name
    assert not store.masks["mothership.curved"].all()
    assert not store.non_finite


def _with_error(monkeypatch: pytest.MonkeyPatch, step: str, field: str, scale: float) -> None:
    """Make the compiled ``step`` write ``field`` times ``1 + scale`` (an injected error)."""
    original = getattr(steps, step)

    def faulty(*args: Any) -> bool:
        written_finite = bool(original(*args))
        values = getattr(args[-1], field)
        values *= 1.0 + scale
        return written_finite

    monkeypatch.setattr(steps, step, faulty)


@pytest.mark.parametrize(
    ("step", "field"),
    [
        ("transport", "velocity_gs"),
        ("transport", "omega_gs"),
        ("direct", "acceleration_gs"),
        ("direct", "frame_q_rate"),
        ("euler", "psi_rate"),
    ],
)
def test_report_of_the_compiled_path_detects_a_wrong_kernel(
    monkeypatch: pytest.MonkeyPatch, step: str, field: str
) -> None:
    """An error of 1e-6 in one kernel's output makes the report inconsistent."""
    from unsteady_frames.core.analysis import analyze
    from unsteady_frames.core.examples import (
        REPORT_MAV,
        REPORT_MOTHERSHIP,
        REPORT_TIME_START,
        REPORT_TIME_STOP,
    )
    from unsteady_frames.core.expressions.trajectory import compile_trajectory

    t = np.linspace(REPORT_TIME_START, REPORT_TIME_STOP, 100)
    bodies = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    assert analyze(*bodies, t).consistency.consistent
    _with_error(monkeypatch, step, field, 1e-6)
    assert not analyze(*bodies, t).consistency.consistent


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_number_a_kernel_overflows_to_is_found(
    monkeypatch: pytest.MonkeyPatch, backend: str
) -> None:
    """Finite R and rbar whose r = R + Q rbar overflows where T points along +x: found."""
    from unsteady_frames.core.analysis import analyze
    from unsteady_frames.core.expressions.trajectory import compile_trajectory

    monkeypatch.setenv(kernels.BACKEND_VARIABLE, backend)
    mothership = compile_trajectory(["exp(709) + cos(t)", "sin(t)", "t"])
    mav_relative = compile_trajectory(["2*exp(709)", "0", "0"])
    t = np.linspace(0.0, 6.0, 50)
    result = analyze(mothership, mav_relative, t)
    found = result.series.non_finite
    assert "mav.position" in found
    tangent_x = result.series.data("mothership.frame.tangent")[:, 0]
    first = int(np.flatnonzero(~np.isfinite(result.series.data("mav.position")).all(axis=1))[0])
    assert found["mav.position"].first == first
    assert tangent_x[first] > 0.0
    assert result.series.verified_finite < t.size


@st.composite
def comparison_inputs(draw: st.DrawFn) -> tuple[FloatArray, FloatArray, FloatArray, np.ndarray]:
    """Time, value, reference and valid for a comparison: vectors, scalars or matrices."""
    n = draw(st.integers(1, 40))
    columns = draw(st.sampled_from([1, 3, 9]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    spread = draw(st.sampled_from([0, 1, 250]))  # magnitudes alike, near or far apart
    lowest = draw(st.integers(-200, 50 - spread))
    scale = 10.0 ** rng.integers(lowest, lowest + spread + 1, size=(n, 1))
    reference = rng.normal(size=(n, columns)) * scale
    delta = rng.normal(size=(n, columns)) * scale * 10.0 ** draw(st.integers(-17, 0))
    delta[rng.random(n) < 0.2] = 0.0  # exact agreement
    if draw(st.booleans()):
        delta[rng.integers(n)] *= 1e250  # beyond the plain sum of squares
    value = reference + delta
    if draw(st.booleans()):
        value[rng.integers(n), 0] = np.nan
    valid = rng.random(n) < 0.8
    return np.sort(rng.uniform(0.0, 10.0, n)), value, reference, valid


@settings(max_examples=150, deadline=None)
@given(comparison_inputs())
def test_comparison_kernel_agrees_with_the_numpy_accumulator(
    x: tuple[FloatArray, FloatArray, FloatArray, np.ndarray],
) -> None:
    """Same count, worst sample and its time, largest reference; sums of squares to rounding."""
    from unsteady_frames.core.consistency import ComparisonAccumulator

    time, value, reference, valid = x
    compiled, numpy_way = ComparisonAccumulator(), ComparisonAccumulator()
    with np.errstate(all="ignore"):
        compiled.add(time, value, reference, valid)
        with pytest.MonkeyPatch.context() as patch:
            patch.setenv(kernels.BACKEND_VARIABLE, "numpy")
            numpy_way.add(time, value, reference, valid)
    assert compiled.count == numpy_way.count
    # unsteady_frames.core.vec.norm may scale a whole array at once: the last bit of a norm may
    # differ
    np.testing.assert_allclose(compiled.max_abs, numpy_way.max_abs, rtol=5e-16)
    assert compiled.at_time == numpy_way.at_time
    np.testing.assert_allclose(compiled.reference_max, numpy_way.reference_max, rtol=5e-16)
    np.testing.assert_allclose(
        compiled.scaled_sum_squares, numpy_way.scaled_sum_squares, rtol=1e-12
    )


@settings(max_examples=80, deadline=None)
@given(inputs())
def test_rounding_bounds_kernel_agrees_with_the_numpy_reference(x: Inputs) -> None:
    """Where the Frenet frame is defined (sine of R', R'' above 1 mrad): equal to rounding."""
    from unsteady_frames.core import vec
    from unsteady_frames.core.kinematics.rounding_kernel import frenet_rate_bounds_kernel
    from unsteady_frames.core.kinematics.rounding_reference import frenet_rate_bounds

    d = x.mothership
    n = d.shape[1]
    first, second = np.empty(n), np.empty(n)
    frenet_rate_bounds_kernel(d, steps.needs_scaling(d, 1, 4), first, second)
    with np.errstate(all="ignore"):
        expected = frenet_rate_bounds(d)
        (u1, _), (u2, _) = vec.scaled(d[1]), vec.scaled(d[2])
        sine = vec.norm(vec.cross(u1, u2)) / (vec.norm(u1) * vec.norm(u2))
    defined = x.mothership_finite & (sine > 1e-3)
    for compiled, numpy_way in zip((first, second), expected, strict=True):
        assert np.isfinite(numpy_way[defined]).all()
        # |R' x R''| loses digits as 1 / sine, differently scaled and unscaled
        np.testing.assert_allclose(compiled[defined], numpy_way[defined], rtol=1e-11)


def test_orthonormality_reads_a_transposed_rotation_in_place() -> None:
    """A transposed view of G gives the statistics of the same Q, copied: bit for bit."""
    from unsteady_frames.core.kinematics.comparison_kernel import orthonormality

    rng = np.random.default_rng(7)
    q, _ = np.linalg.qr(rng.normal(size=(50, 3, 3)))
    q[3, 0, 1] += 1e-9  # one frame off
    valid = rng.random(50) < 0.9
    rotation = np.ascontiguousarray(np.swapaxes(q, -1, -2))  # G = Q^T, as the store holds it
    view = np.swapaxes(rotation, -1, -2)
    assert not view.flags.c_contiguous
    assert orthonormality(view, valid) == orthonormality(np.ascontiguousarray(q), valid)
    count, deviation, det_min, det_max = orthonormality(view, valid)
    assert count == int(valid.sum())
    assert deviation == pytest.approx(1e-9, rel=0.5) if valid[3] else deviation < 1e-14
    assert -1.0 - 1e-9 < det_min <= det_max < 1.0 + 1e-9


def _kernel_modules() -> list[str]:
    """Every module holding numba functions: the kernels' machinery and each ``*_kernel``."""
    names = [f"{kernels.__name__}.{info.name}" for info in pkgutil.iter_modules(kernels.__path__)]
    names += [
        f"{kinematics.__name__}.{info.name}"
        for info in pkgutil.iter_modules(kinematics.__path__)
        if info.name.endswith("_kernel")
    ]
    return names


def _signatures() -> dict[str, int]:
    """Compiled signatures of every numba function of the kernels, by name."""
    found = {}
    for module_name in _kernel_modules():
        module = importlib.import_module(module_name)
        info_name = module_name.rsplit(".", 1)[1]
        for name, item in vars(module).items():
            if hasattr(item, "signatures") and hasattr(item, "py_func"):
                found[f"{info_name}.{name}"] = len(item.signatures)
    return found


def test_no_kernel_compiles_again_after_the_report_example() -> None:
    """Other inputs, extremes, gaps and long grids reuse the report example's machine code.

    The service's warm-up runs :func:`unsteady_frames.core.warm.warm_up` and analyses
    the report example; a request that made numba compile a new signature
    would cost seconds.
    """
    from unsteady_frames.core.analysis import analyze
    from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
    from unsteady_frames.core.expressions.trajectory import compile_trajectory
    from unsteady_frames.core.warm import warm_up

    warm_up()
    report = compile_trajectory(REPORT_MOTHERSHIP), compile_trajectory(REPORT_MAV)
    analyze(*report, np.linspace(0.0, 6.0, 100))
    before = _signatures()
    cases = [
        (["1e-12*cos(t)", "1e-12*sin(t)", "1e-12*t"], ["1", "0", "0"], np.linspace(0, 6, 50)),
        (["exp(t)*cos(t)", "exp(t)*sin(t)", "t"], ["1/t", "0", "0"], np.array([0, 1, 2, 800.0])),
        (["t", "t**3", "0"], ["0", "0", "0"], np.linspace(-1, 1, 41)),
        (["cos(t)", "sin(t)", "0"], ["t", "1", "0"], np.linspace(0, 6, 70_001)),
    ]
    for mothership, mav_relative, t in cases:
        analyze(compile_trajectory(mothership), compile_trajectory(mav_relative), t)
    assert _signatures() == before
