"""Identities between the returned fields (math.md section 11).

Each check reads the series exactly as the result returns them (the
:class:`~unsteady_frames.core.series_store.SeriesStore` of a chunk, at the samples ``every``) and
compares them with each other or with
jets that neither approach returns, so that a single wrong returned number
(one field off by 1e-6, a sign, a transpose) cannot pass:

- ``frenet_serret``: T' = s kappa N, N' = -s kappa T + s tau B, B' = -s tau N,
  with the returned s, kappa, tau, T, N, B and the primes from jets of the
  frame (exact derivatives of the normalised X' and X' x X'').
- ``speed``: the returned speed against |returned velocity|, every body.
- ``acceleration_components``: hypot(a_T, a_N) against |returned
  acceleration| (a_T^2 + a_N^2 = |a|^2 without squaring), every body.
- ``relative_position``: returned rho against G^T rbar from the returned
  G and rbar.
- ``euler_rotation``: R3(psi) R1(theta) R3(phi) from the returned angles
  against the returned G.
- ``euler_body_rates``: the 3-1-3 kinematic relation on the returned angles
  and rates, and the returned body rates, against the returned
  angular_velocity_frenet.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import vec
from unsteady_frames.core.consistency import ComparisonAccumulator
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

BODIES = ("mothership", "mav_relative", "mav_transport", "mav_direct")
"""The bodies of the speed and acceleration-components identities."""

ALL = slice(None)


class _Returned:
    """The returned series of one store at the samples ``every``."""

    def __init__(self, store: SeriesStore, every: slice) -> None:
        self.store = store
        self.every = every

    def data(self, name: str) -> FloatArray:
        """Return the series ``name`` at the samples (a view)."""
        return self.store.data(name)[self.every]

    def defined(self, *names: str) -> BoolArray:
        """Return where every one of the series ``names`` is defined."""
        valid = self.store.valid(names[0])[self.every]
        for name in names[1:]:
            valid = valid & self.store.valid(name)[self.every]
        return valid


def _accumulate(
    time: FloatArray, value: FloatArray, reference: FloatArray, valid: BoolArray
) -> ComparisonAccumulator:
    accumulator = ComparisonAccumulator()
    accumulator.add(time, value, reference, valid)
    return accumulator


def frenet_serret(
    time: FloatArray, returned: _Returned, body: str, frame_rate: FloatArray
) -> ComparisonAccumulator:
    """Check T', N', B' of the frame's jets against the Frenet-Serret right-hand sides (N, 9).

    ``frame_rate`` is Q' = [T' N' B'] from the jets (shape (N, 3, 3)) at the
    samples of ``returned`` (``time`` too); ``body`` is ``mothership`` or ``mav_relative``.
    """
    s, kappa, tau = (returned.data(f"{body}.{n}") for n in ("speed", "curvature", "torsion"))
    tangent, normal, binormal = (
        returned.data(f"{body}.frame.{n}") for n in ("tangent", "normal", "binormal")
    )
    s_kappa, s_tau = (s * kappa)[:, None], (s * tau)[:, None]
    right = np.concatenate(
        [s_kappa * normal, -s_kappa * tangent + s_tau * binormal, -s_tau * normal], axis=1
    )
    left = np.concatenate([frame_rate[:, :, 0], frame_rate[:, :, 1], frame_rate[:, :, 2]], axis=1)
    valid = returned.defined(f"{body}.torsion", f"{body}.frame.normal", f"{body}.speed")
    return _accumulate(time, right, left, valid)


_MOTIONS = {
    "mothership": ("mothership.{}", "mothership.velocity", "mothership.acceleration"),
    "mav_relative": ("mav_relative.{}", "mav_relative.velocity", "mav_relative.acceleration"),
    "mav_transport": ("mav.{}.transport", "mav.velocity.transport", "mav.acceleration.transport"),
    "mav_direct": ("mav.{}.direct", "mav.velocity.direct", "mav.acceleration.direct"),
}
"""Per body of :data:`BODIES`: the pattern of its intrinsic series, its v and its a."""


def intrinsic(
    time: FloatArray, returned: _Returned
) -> tuple[dict[str, ComparisonAccumulator], dict[str, ComparisonAccumulator]]:
    """Check (speed, acceleration_components) for every body, keyed by :data:`BODIES`."""
    speed = {}
    components = {}
    for body, (pattern, velocity, acceleration) in _MOTIONS.items():
        s = pattern.format("speed")
        a_t = pattern.format("tangential_acceleration")
        a_n = pattern.format("normal_acceleration")
        speed[body] = _accumulate(
            time,
            returned.data(s),
            vec.norm(returned.data(velocity)),
            returned.defined(s, velocity),
        )
        components[body] = _accumulate(
            time,
            np.hypot(returned.data(a_t), returned.data(a_n)),
            vec.norm(returned.data(acceleration)),
            returned.defined(a_t, a_n, acceleration),
        )
    return speed, components


def relative_position(time: FloatArray, returned: _Returned) -> ComparisonAccumulator:
    """Check the returned rho against G^T rbar (returned G and rbar)."""
    g = returned.data("frame_motion.rotation")
    rbar = returned.data("mav_relative.position")
    rho = g[:, 0, :] * rbar[:, 0:1] + g[:, 1, :] * rbar[:, 1:2] + g[:, 2, :] * rbar[:, 2:3]
    valid = returned.defined(
        "mav.relative_position", "frame_motion.rotation", "mav_relative.position"
    )
    return _accumulate(time, returned.data("mav.relative_position"), rho, valid)


def rotation_313(phi: FloatArray, theta: FloatArray, psi: FloatArray) -> FloatArray:
    """Return G = R3(psi) R1(theta) R3(phi), shape (N, 3, 3), written out entry by entry."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    g = np.empty((*phi.shape, 3, 3))
    g[:, 0, 0] = cp * cf - sp * ct * sf
    g[:, 0, 1] = cp * sf + sp * ct * cf
    g[:, 0, 2] = sp * st
    g[:, 1, 0] = -sp * cf - cp * ct * sf
    g[:, 1, 1] = -sp * sf + cp * ct * cf
    g[:, 1, 2] = cp * st
    g[:, 2, 0] = st * sf
    g[:, 2, 1] = -st * cf
    g[:, 2, 2] = ct
    return g


_ANGLES = "frame_motion.euler_angles."
_RATES = "frame_motion.euler_rates."


def euler_rotation(time: FloatArray, returned: _Returned) -> ComparisonAccumulator:
    """Check G from the returned angles against the returned G, where the angles are regular."""
    phi, theta, psi = (returned.data(_ANGLES + n) for n in ("phi", "theta", "psi"))
    valid = returned.defined(_ANGLES + "phi", _ANGLES + "psi", "frame_motion.rotation")
    return _accumulate(
        time, rotation_313(phi, theta, psi), returned.data("frame_motion.rotation"), valid
    )


def euler_body_rates(time: FloatArray, returned: _Returned) -> ComparisonAccumulator:
    """Check the body rates from the returned angles and rates, and the returned ones."""
    phi_rate, theta_rate, psi_rate = (returned.data(_RATES + n) for n in ("phi", "theta", "psi"))
    theta, psi = returned.data(_ANGLES + "theta"), returned.data(_ANGLES + "psi")
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(psi), np.cos(psi)
    body = np.stack(
        [
            phi_rate * st * sp + theta_rate * cp,
            phi_rate * st * cp - theta_rate * sp,
            phi_rate * ct + psi_rate,
        ],
        axis=-1,
    )
    omega_frenet = returned.data("frame_motion.angular_velocity_frenet")
    value = np.concatenate([body, returned.data("frame_motion.euler_body_rates")], axis=1)
    reference = np.concatenate([omega_frenet, omega_frenet], axis=1)
    valid = returned.defined(
        _RATES + "phi", "frame_motion.euler_body_rates", "frame_motion.angular_velocity_frenet"
    )
    return _accumulate(time, value, reference, valid)


def all_identities(
    time: FloatArray,
    every: slice,
    store: SeriesStore,
    mothership_frame_rate: FloatArray,
    mav_relative_frame_rate: FloatArray,
) -> dict[str, ComparisonAccumulator]:
    """Check every identity on the returned series, flat by report name.

    ``time`` are the times of the samples ``every`` of ``store``; the frame
    rates Q' (each (n, 3, 3)) are given at those samples.
    """
    returned = _Returned(store, every)
    out = {
        "frenet_serret.mothership": frenet_serret(
            time, returned, "mothership", mothership_frame_rate
        ),
        "frenet_serret.mav_relative": frenet_serret(
            time, returned, "mav_relative", mav_relative_frame_rate
        ),
        "relative_position": relative_position(time, returned),
        "euler_rotation": euler_rotation(time, returned),
        "euler_body_rates": euler_body_rates(time, returned),
    }
    speed, components = intrinsic(time, returned)
    out.update({f"speed.{body}": value for body, value in speed.items()})
    out.update({f"acceleration_components.{body}": value for body, value in components.items()})
    return out
