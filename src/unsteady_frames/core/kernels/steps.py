"""The per-sample steps of a chunk, on the backend :func:`core.kernels.backend` chooses.

Each function has the signature of its twin in :mod:`unsteady_frames.core.kernels.reference`
and writes into the given arrays.  With numba they run the compiled kernels
(:mod:`unsteady_frames.core.kernels.curve`, ``transport``, ``direct``, ``euler``, ``motion``);
without it, or with ``UNSTEADY_FRAMES_KERNELS=numpy``, the numpy reference.
The choice is made on every call, so tests can switch it.

Each step returns whether every number it wrote is finite, as the compiled
kernel found while writing it; the numpy reference does not look and returns
False, so :meth:`unsteady_frames.core.result.SeriesStore.find_non_finite` scans.
"""

from __future__ import annotations

from types import ModuleType

from unsteady_frames.core.kernels import backend, reference
from unsteady_frames.core.kernels.arrays import (
    CurveArrays,
    DirectArrays,
    EulerArrays,
    MotionArrays,
    TransportArrays,
)
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

_compiled: dict[str, ModuleType] = {}


def _kernel(name: str) -> ModuleType | None:
    """Return the compiled kernel module ``name``, or None when the numpy reference runs."""
    if backend() != "numba":
        return None
    if not _compiled:
        from unsteady_frames.core.kernels import curve as curve_kernels
        from unsteady_frames.core.kernels import direct as direct_kernels
        from unsteady_frames.core.kernels import euler as euler_kernels
        from unsteady_frames.core.kernels import inputs as inputs_kernels
        from unsteady_frames.core.kernels import motion as motion_kernels
        from unsteady_frames.core.kernels import transport as transport_kernels

        _compiled.update(
            curve=curve_kernels,
            transport=transport_kernels,
            direct=direct_kernels,
            euler=euler_kernels,
            inputs=inputs_kernels,
            motion=motion_kernels,
        )
    return _compiled[name]


def needs_scaling(d: FloatArray, first: int, last: int) -> bool:
    """Whether some nonzero |d[k]|, k in first .. last, leaves ``core.vec``'s safe range."""
    kernels = _kernel("curve")
    if kernels is None:
        return reference.needs_scaling(d, first, last)
    return bool(kernels.needs_scaling(d, first, last))


def inputs(
    d: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    acceleration: FloatArray,
    finite: BoolArray,
) -> int:
    """Mark where ``d`` is finite, copy X, X', X'' out (0 elsewhere); the samples that are not."""
    kernels = _kernel("inputs")
    if kernels is None:
        return reference.inputs(d, position, velocity, acceleration, finite)
    return int(kernels.inputs_kernel(d, position, velocity, acceleration, finite))


def curve(d: FloatArray, dt: FloatArray, finite: BoolArray, scaled: bool, out: CurveArrays) -> bool:
    """Frenet state and (moving, curved) of a curve from its derivatives (K + 1, N, 3), K >= 3."""
    kernels = _kernel("curve")
    if kernels is None:
        reference.curve(d, dt, finite, scaled, out)
        return False  # the numpy reference: find_non_finite scans
    return bool(
        kernels.curve_kernel(
            d,
            dt,
            finite,
            scaled,
            out.speed,
            out.tangential_acceleration,
            out.normal_acceleration,
            out.curvature,
            out.torsion,
            out.tangent,
            out.normal,
            out.binormal,
            out.moving,
            out.curved,
        )
    )


def transport(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: TransportArrays,
) -> bool:
    """Darboux omega, alpha and the transport theorem (math.md section 4)."""
    kernels = _kernel("transport")
    if kernels is None:
        reference.transport(mothership, mav_relative, frame_valid, mav_relative_finite, scaled, out)
        return False  # the numpy reference: find_non_finite scans
    return bool(
        kernels.transport_kernel(
            mothership,
            mav_relative,
            frame_valid,
            mav_relative_finite,
            scaled,
            out.omega_gs,
            out.omega_frenet,
            out.alpha_gs,
            out.relative_position_gs,
            out.position_gs,
            out.velocity_gs,
            out.acceleration_gs,
        )
    )


def direct(
    mothership: FloatArray,
    mav_relative: FloatArray,
    frame_valid: BoolArray,
    mav_relative_finite: BoolArray,
    scaled: bool,
    out: DirectArrays,
) -> bool:
    """Jets of the frame and of r = R + Q rbar (math.md section 5)."""
    kernels = _kernel("direct")
    if kernels is None:
        reference.direct(mothership, mav_relative, frame_valid, mav_relative_finite, scaled, out)
        return False  # the numpy reference: find_non_finite scans
    return bool(
        kernels.direct_kernel(
            mothership,
            mav_relative,
            frame_valid,
            mav_relative_finite,
            scaled,
            out.position_gs,
            out.velocity_gs,
            out.acceleration_gs,
            out.frame_q,
            out.frame_q_rate,
        )
    )


def euler(
    frame_q: FloatArray, frame_q_rate: FloatArray, frame_valid: BoolArray, out: EulerArrays
) -> bool:
    """3-1-3 angles and rates of G = Q^T, the body rates and Q omega_F (math.md section 6)."""
    kernels = _kernel("euler")
    if kernels is None:
        reference.euler(frame_q, frame_q_rate, frame_valid, out)
        return False  # the numpy reference: find_non_finite scans
    written_finite = bool(
        kernels.euler_kernel(
            frame_q,
            frame_q_rate,
            frame_valid,
            out.phi,
            out.theta,
            out.psi,
            out.phi_rate,
            out.theta_rate,
            out.psi_rate,
            out.angular_velocity_frenet,
            out.angular_velocity_gs,
            out.regular,
        )
    )
    kernels.angles(frame_q, out.regular, out.phi, out.theta, out.psi)
    return written_finite


def motion(
    velocity: FloatArray,
    acceleration: FloatArray,
    valid: BoolArray,
    dt: FloatArray,
    out: MotionArrays,
) -> bool:
    """Speed, a_T and a_N of (v, a) and where the speed is nonzero."""
    kernels = _kernel("motion")
    if kernels is None:
        reference.motion(velocity, acceleration, valid, dt, out)
        return False  # the numpy reference: find_non_finite scans
    return bool(
        kernels.motion_kernel(
            velocity,
            acceleration,
            valid,
            dt,
            out.speed,
            out.tangential_acceleration,
            out.normal_acceleration,
            out.moving,
        )
    )
