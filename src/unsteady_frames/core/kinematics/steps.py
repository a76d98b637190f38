"""The per-sample steps of a chunk, each on the backend :func:`core.kernels.backend` names.

Each step runs the compiled kernel of its concept (``X_kernel.py``) under numba, and
otherwise, or with ``UNSTEADY_FRAMES_KERNELS=numpy``, its numpy reference
(``X_reference.py``): the same reference the kernels are tested against.  The choice
is made on every call, so tests can switch it.

A reference step takes the inputs and the output group (:mod:`.arrays`) and reads
the thresholds of :mod:`unsteady_frames.core.thresholds` itself; the kernel takes the
inputs, the thresholds (:func:`frenet_limits`, :func:`motion_limits`, read here on every
call, so that a changed threshold reaches compiled code numba has cached) and the
group's arrays.

Each step returns whether every number it wrote is finite, as the compiled
kernel found while writing it; the numpy reference does not look and returns
False, so :meth:`unsteady_frames.core.result.SeriesStore.find_non_finite` scans.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.kernels import backend
from unsteady_frames.core.kinematics import (
    comparison_reference,
    direct_reference,
    euler_reference,
    frenet_reference,
    inputs_reference,
    motion_reference,
    rounding_reference,
    transport_reference,
)
from unsteady_frames.core.kinematics.arrays import (
    CurveArrays,
    DirectArrays,
    EulerArrays,
    MotionArrays,
    TransportArrays,
)
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


def _kernel(concept: str) -> ModuleType | None:
    """Return the compiled module ``{concept}_kernel``, or None when the reference runs."""
    if backend() != "numba":
        return None
    return importlib.import_module(f"unsteady_frames.core.kinematics.{concept}_kernel")


def frenet_limits() -> tuple[float, float, float, float]:
    """Return the thresholds the Frenet kernel applies, as they are now."""
    return (
        thresholds.SPEED_RTOL,
        thresholds.SINE_TOL,
        thresholds.ACCELERATION_RTOL,
        thresholds.TINY_SPEED,
    )


def motion_limits() -> tuple[float, float]:
    """Return the thresholds the motion kernel applies, as they are now."""
    return thresholds.SPEED_RTOL, thresholds.PRODUCT_SAFE


def _run(
    concept: str,
    kernel: str,
    reference: Callable[..., None],
    inputs: tuple[Any, ...],
    out: Any,
    limits: tuple[Any, ...] = (),
) -> bool:
    """Run the step ``kernel`` of ``concept`` on ``inputs`` into the group ``out``."""
    compiled = _kernel(concept)
    if compiled is None:
        with np.errstate(over="ignore", invalid="ignore"):  # masked: find_non_finite scans
            reference(*inputs, out)
        return False
    return bool(getattr(compiled, kernel)(*inputs, *limits, *out.columns()))


def needs_scaling(d: FloatArray, first: int, last: int) -> bool:
    """Whether some nonzero |d[k]|, k in first .. last, leaves ``core.vec``'s safe range."""
    compiled = _kernel("frenet")
    if compiled is None:
        return frenet_reference.needs_scaling(d, first, last)
    return bool(compiled.needs_scaling(d, first, last, (vec.SAFE_MIN, vec.SAFE_MAX)))


def inputs(
    d: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    finite: BoolArray,
) -> int:
    """Mark where ``d`` is finite, copy X, X', X'' out (0 elsewhere); the samples that are not."""
    compiled = _kernel("inputs")
    if compiled is None:
        return inputs_reference.inputs_step(d, position, velocity, acceleration, finite)
    return int(compiled.inputs_kernel(d, position, velocity, acceleration, finite))


def curve(d: FloatArray, dt: FloatArray, finite: BoolArray, scaled: bool, out: CurveArrays) -> bool:
    """Frenet state and (moving, curved) of a curve from its derivatives (K + 1, N, 3), K >= 3."""
    step = frenet_reference.curve_step
    return _run("frenet", "curve_kernel", step, (d, dt, finite, scaled), out, (frenet_limits(),))


def transport(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: TransportArrays,
) -> bool:
    """Darboux omega, alpha and the transport theorem (math.md section 4)."""
    given = (mothership, mav_relative, frame_valid, mav_relative_finite, scaled)
    return _run("transport", "transport_kernel", transport_reference.transport_step, given, out)


def direct(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: DirectArrays,
) -> bool:
    """Jets of the frame and of r = R + Q rbar (math.md section 5)."""
    given = (mothership, mav_relative, frame_valid, mav_relative_finite, scaled)
    return _run("direct", "direct_kernel", direct_reference.direct_step, given, out)


def euler(
    frame_q: FloatArray, frame_q_rate: FloatArray, frame_valid: BoolArray, out: EulerArrays
) -> bool:
    """3-1-3 angles and rates of G = Q^T, the body rates and Q omega_F (math.md section 6)."""
    step = euler_reference.euler_step
    given = (frame_q, frame_q_rate, frame_valid)
    written_finite = _run("euler", "euler_kernel", step, given, out, (thresholds.EULER_SINE_TOL,))
    compiled = _kernel("euler")
    if compiled is not None:  # the kernel wrote sin(theta), 0, 0: the angles from them
        compiled.angles(frame_q, out.regular, out.phi, out.theta, out.psi)
    return written_finite


def motion(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: BoolArray,
    dt: FloatArray,
    out: MotionArrays,
) -> bool:
    """Speed, a_T and a_N of (v, a) and where the speed is nonzero."""
    step = motion_reference.motion_step
    given = (velocity, acceleration, valid, dt)
    return _run("motion", "motion_kernel", step, given, out, (motion_limits(),))


def frenet_rate_bounds(
    derivatives: FloatArray, scale: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Return the rounding bounds e1 of Q' (1/T) and e2 of Q'' (1/T^2), each (N,).

    See :func:`.rounding_reference.frenet_rate_bounds`; ``derivatives`` (5, N, 3).
    """
    compiled = _kernel("rounding")
    if compiled is None:
        return rounding_reference.frenet_rate_bounds(derivatives, scale)
    first, second = np.empty(derivatives.shape[1]), np.empty(derivatives.shape[1])
    compiled.frenet_rate_bounds_kernel(derivatives, scale, first, second)
    return first, second


def compare(
    time: FloatArray, value: FloatArray, reference: FloatArray, valid: BoolArray
) -> tuple[int, float, float, float, float]:
    """(count, max |delta|, its time, sum (|delta| / max)^2, max |reference|) where ``valid``."""
    compiled = _kernel("comparison")
    if compiled is None:
        return comparison_reference.compare(time, value, reference, valid)
    found: tuple[int, float, float, float, float] = compiled.compare(time, value, reference, valid)
    return found


def orthonormality(frame_q: FloatArray, valid: BoolArray) -> tuple[int, float, float, float]:
    """(count, max |Q^T Q - I|, min det Q, max det Q) of ``frame_q`` (N, 3, 3) where ``valid``."""
    compiled = _kernel("comparison")
    if compiled is None:
        return comparison_reference.orthonormality(frame_q, valid)
    found: tuple[int, float, float, float] = compiled.orthonormality(frame_q, valid)
    return found
