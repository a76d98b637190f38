"""The per-sample steps of a chunk, each on the backend :func:`core.kernels.backend` names.

Each step runs the compiled kernel of its concept (``X_kernel.py``) under numba, and
otherwise, or with ``UNSTEADY_FRAMES_KERNELS=numpy``, its numpy reference
(``X_reference.py``): the same reference the kernels are tested against.  The choice
is made on every call, so tests can switch it.

A reference step takes the inputs and the output group (:mod:`.arrays`) and reads
the thresholds of :mod:`unsteady_frames.core.thresholds` itself; the kernel takes the
inputs, the thresholds (:func:`frenet_limits`, :func:`motion_limits`, read here on every
call, so that a changed threshold reaches compiled code numba has cached) and the
group's arrays.  The transport and direct steps take the same
:class:`~.arrays.PathInputs`: the two approaches share their inputs, not code.

Each step returns whether every number it wrote is finite, as the compiled
kernel found while writing it; the numpy reference does not look and returns
False, so :meth:`unsteady_frames.core.series_store.SeriesStore.find_non_finite` scans.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from functools import partial
from types import ModuleType
from typing import Any

import numpy as np

from unsteady_frames.core import thresholds, vec
from unsteady_frames.core.kernels import backend
from unsteady_frames.core.kinematics import (
    arrays,
    comparison_reference,
    direct_reference,
    euler_reference,
    frenet_reference,
    inputs_reference,
    motion_reference,
    rounding_reference,
    transport_reference,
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
    concept: str, kernel: str, reference: Callable[[], None], inputs: tuple[Any, ...], out: Any
) -> bool:
    """Run the kernel ``kernel`` of ``concept`` on ``inputs`` into the group ``out``.

    On the numpy backend ``reference`` runs instead (the reference step, its
    arguments bound), and the step says nothing of finiteness (False).
    """
    compiled = _kernel(concept)
    if compiled is None:
        with np.errstate(over="ignore", invalid="ignore"):  # masked: find_non_finite scans
            reference()
        return False
    return bool(getattr(compiled, kernel)(*inputs, *out.columns()))


def needs_scaling(d: FloatArray, first: int, last: int) -> bool:
    """Whether some nonzero |d[k]|, k in first .. last, leaves ``core.vec``'s safe range."""
    compiled = _kernel("frenet")
    if compiled is None:
        return frenet_reference.needs_scaling(d, first, last)
    return bool(compiled.needs_scaling(d, first, last, (vec.SAFE_MIN, vec.SAFE_MAX)))


def inputs(d: FloatArray, out: arrays.InputArrays) -> int:
    """Mark where ``d`` is finite, copy X, X', X'' out (0 elsewhere); the samples that are not."""
    compiled = _kernel("inputs")
    if compiled is None:
        return inputs_reference.inputs_step(d, out)
    return int(compiled.inputs_kernel(d, *out.columns()))


def curve(
    d: FloatArray, dt: FloatArray, finite: BoolArray, scaled: bool, out: arrays.CurveArrays
) -> bool:
    """Frenet state and (moving, curved) of a curve from its derivatives (K + 1, N, 3), K >= 3."""
    reference = partial(frenet_reference.curve_step, d, dt, finite, scaled, out)
    given = (d, dt, finite, scaled, frenet_limits())
    return _run("frenet", "curve_kernel", reference, given, out)


def transport(given: arrays.PathInputs, out: arrays.TransportArrays) -> bool:
    """Darboux omega, alpha and the transport theorem (math.md section 4)."""
    reference = partial(transport_reference.transport_step, given, out)
    return _run("transport", "transport_kernel", reference, given.columns(), out)


def direct(given: arrays.PathInputs, out: arrays.DirectArrays) -> bool:
    """Jets of the frame and of r = R + Q rbar (math.md section 5)."""
    reference = partial(direct_reference.direct_step, given, out)
    return _run("direct", "direct_kernel", reference, given.columns(), out)


def euler(
    frame_q: FloatArray, frame_q_rate: FloatArray, frame_valid: BoolArray, out: arrays.EulerArrays
) -> bool:
    """3-1-3 angles and rates of G = Q^T, the body rates and Q omega_F (math.md section 6)."""
    reference = partial(euler_reference.euler_step, frame_q, frame_q_rate, frame_valid, out)
    given = (frame_q, frame_q_rate, frame_valid, thresholds.EULER_SINE_TOL)
    written_finite = _run("euler", "euler_kernel", reference, given, out)
    compiled = _kernel("euler")
    if compiled is not None:  # the kernel wrote sin(theta), 0, 0: the angles from them
        compiled.angles(frame_q, out.regular, out.phi, out.theta, out.psi)
    return written_finite


def motion(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: BoolArray,
    dt: FloatArray,
    out: arrays.MotionArrays,
) -> bool:
    """Speed, a_T and a_N of (v, a) and where the speed is nonzero."""
    reference = partial(motion_reference.motion_step, velocity, acceleration, valid, dt, out)
    given = (velocity, acceleration, valid, dt, motion_limits())
    return _run("motion", "motion_kernel", reference, given, out)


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
