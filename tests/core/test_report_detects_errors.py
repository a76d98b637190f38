"""The consistency report can fail: every class of injected error makes it inconsistent.

Each test injects one error into the core through monkeypatching (the
transport path, the returned fields, the Euler angles, the Darboux vector,
the input derivatives) and asserts that ``consistent`` becomes false, on the
report's example and on a helix.  A control test runs the same harness with
no error and asserts ``consistent`` stays true, so that a failing harness
cannot pass for a detected error.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import unsteady_frames.core.pipeline.frenet_chunk
from unsteady_frames.core import kernels, vec
from unsteady_frames.core.analysis import analyze
from unsteady_frames.core.consistency_report import ConsistencyReport
from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.kinematics import euler_reference, transport_reference
from unsteady_frames.core.kinematics.transport_reference import (
    FrameRotation,
    TransportKinematics,
    frenet_to_gs,
)

CASES = {
    "report example": (REPORT_MOTHERSHIP, REPORT_MAV, np.linspace(0.0, 2.0 * np.pi, 100)),
    "helix": (["3*cos(t)", "3*sin(t)", "4*t"], REPORT_MAV, np.linspace(-1.0, 5.0, 61)),
}

Patch = Callable[[pytest.MonkeyPatch], None]


@pytest.fixture(autouse=True)
def _numpy_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    """Run the numpy reference of the pipeline's steps: the errors are injected there.

    It is the Frenet chunk's own code on the numpy backend; the compiled kernels
    agree with it to rounding (tests/core/kernels/test_kernels.py), and errors in their outputs
    are detected too (``test_kernels``, injected errors).
    """
    monkeypatch.setenv(kernels.BACKEND_VARIABLE, "numpy")


def _report(case: str) -> ConsistencyReport:
    mothership, mav, t = CASES[case]
    return analyze(compile_trajectory(mothership), compile_trajectory(mav), t).consistency


def _failed(report: ConsistencyReport) -> list[str]:
    """Names of the failed checks (for the assertion messages)."""
    named = {
        "velocity": report.velocity,
        "acceleration": report.acceleration,
        "angular_velocity": report.angular_velocity,
        "position": report.position,
        "orthonormality": report.orthonormality,
    }
    for body in ("mothership", "mav_relative"):
        for k, c in enumerate(getattr(report.derivatives, body).orders, start=1):
            named[f"derivatives.{body}.{k}"] = c
    named["derivatives.mav_velocity"] = report.derivatives.mav_velocity
    named["derivatives.mav_acceleration"] = report.derivatives.mav_acceleration
    identities = report.identities
    for group in ("frenet_serret", "speed", "acceleration_components"):
        for body, c in getattr(identities, group).items():
            named[f"identities.{group}.{body}"] = c
    for name in ("relative_position", "euler_rotation", "euler_body_rates"):
        named[f"identities.{name}"] = getattr(identities, name)
    return [name for name, c in named.items() if not c.passed]


# ----------------------------------------------------------------------------
# the transport path, with one fault


V_TERMS = ("R'", "Q rbar'", "omega x rho")
A_TERMS = ("R''", "Q rbar''", "alpha x rho", "2 omega x Q rbar'", "omega x (omega x rho)")


def _faulty_transport(
    fault: str | None = None, term: str | None = None, sign: float = 0.0
) -> Callable[..., TransportKinematics]:
    """core.kinematics.transport_reference.transport_kinematics written out, with one fault.

    ``fault``: "r_for_rho" (the full r as the lever arm), "omega_frenet"
    (Frenet components of omega used as GS ones), "q_transposed"; or
    ``term`` multiplied by ``sign`` (0: dropped, -1: sign flipped).
    """

    def transport(
        mothership: np.ndarray, frame_q: np.ndarray, rbar: np.ndarray, rotation: FrameRotation
    ) -> TransportKinematics:
        q = np.swapaxes(frame_q, -1, -2) if fault == "q_transposed" else frame_q
        rho = frenet_to_gs(q, rbar[0])
        r = mothership[0] + rho
        rel_v, rel_a = frenet_to_gs(q, rbar[1]), frenet_to_gs(q, rbar[2])
        omega = rotation.omega_frenet if fault == "omega_frenet" else rotation.omega_gs
        lever = r if fault == "r_for_rho" else rho
        terms = {
            "R'": mothership[1],
            "Q rbar'": rel_v,
            "omega x rho": vec.cross(omega, lever),
            "R''": mothership[2],
            "Q rbar''": rel_a,
            "alpha x rho": vec.cross(rotation.alpha_gs, lever),
            "2 omega x Q rbar'": 2.0 * vec.cross(omega, rel_v),
            "omega x (omega x rho)": vec.cross(omega, vec.cross(omega, lever)),
        }
        if term is not None:
            terms[term] = sign * terms[term]
        return TransportKinematics(
            relative_position_gs=rho,
            position_gs=r,
            velocity_gs=sum(terms[name] for name in V_TERMS),
            acceleration_gs=sum(terms[name] for name in A_TERMS),
        )

    return transport


def _patch_transport(**fault: Any) -> Patch:
    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(transport_reference, "transport_kinematics", _faulty_transport(**fault))

    return patch


def _returned_g_instead_of_q(field: str) -> Patch:
    """Patch the returned r (``position_gs``) or rho (``relative_position_gs``) to use G."""
    original = transport_reference.transport_kinematics

    def transport(mothership, frame_q, rbar, rotation):  # type: ignore[no-untyped-def]
        right = original(mothership, frame_q, rbar, rotation)
        rho = frenet_to_gs(np.swapaxes(frame_q, -1, -2), rbar[0])
        wrong = {"relative_position_gs": rho, "position_gs": mothership[0] + rho}[field]
        return dataclasses.replace(right, **{field: wrong})

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(transport_reference, "transport_kinematics", transport)

    return patch


# ----------------------------------------------------------------------------
# returned fields


def _wrap_assemble(change: Callable[[dict[str, Any]], None]) -> Patch:
    """Edit the chunk's returned series (by name) once the steps have written them.

    The Frenet chunk's stencil checks and identities read the series from the store
    (its last argument, the chunk's window): they are edited there first.
    """
    chunk = unsteady_frames.core.pipeline.frenet_chunk
    original = chunk.stencil_checks

    def checks(*args: Any) -> None:
        arrays = args[-1].arrays
        series = dict(arrays)
        change(series)
        for name, values in series.items():
            if values is not arrays[name]:
                arrays[name][...] = values
        original(*args)

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(chunk, "stencil_checks", checks)

    return patch


def _frame_field(name: str) -> Patch:
    """Patch an angle 1e-6 relative off; a rate off by 1e-6 of the frame's angular speed."""

    def change(series: dict[str, Any]) -> None:
        if "rates" in name:
            scale = np.abs(series["frame_motion.angular_velocity_frenet"]).max()
            series[name] = series[name] + 1e-6 * scale
        else:
            series[name] = series[name] * (1.0 + 1e-6)

    return _wrap_assemble(change)


def _transposed_rotation() -> Patch:
    def change(series: dict[str, Any]) -> None:
        series["frame_motion.rotation"] = np.swapaxes(
            series["frame_motion.rotation"], -1, -2
        ).copy()

    return _wrap_assemble(change)


def _scaled_series(name: str, factor: float = 1.0 + 1e-6) -> Patch:
    """Scale one returned series, e.g. ``mav.speed.direct`` or ``mothership.torsion``."""

    def change(series: dict[str, Any]) -> None:
        series[name] = series[name] * factor

    return _wrap_assemble(change)


# ----------------------------------------------------------------------------
# the rotation, the Euler angles, the inputs


def _torsion_sign_in_use() -> Patch:
    original = transport_reference.darboux_rotation

    def rotation(frame, *derivatives, **options):  # type: ignore[no-untyped-def]
        return original(dataclasses.replace(frame, torsion=-frame.torsion), *derivatives, **options)

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(transport_reference, "darboux_rotation", rotation)

    return patch


def _wrong_alpha(kind: str) -> Patch:
    """Alpha with its (s kappa)' B term dropped, or with s kappa B' added, not subtracted.

    omega' = (s tau)' T + s tau T' + (s kappa)' B + s kappa B', where the T' and
    B' terms cancel (T' = s kappa N, B' = -s tau N); the sign error leaves
    2 s^2 kappa tau N.
    """
    original = transport_reference.darboux_rotation

    def rotation(frame, *derivatives, **options):  # type: ignore[no-untyped-def]
        right = original(frame, *derivatives, **options)
        if kind == "binormal term dropped":
            b = frame.binormal
            alpha = right.alpha_gs - vec.dot(right.alpha_gs, b)[:, None] * b
        else:
            s_kappa_s_tau = frame.speed**2 * frame.curvature * frame.torsion
            alpha = right.alpha_gs + 2.0 * s_kappa_s_tau[:, None] * frame.normal
        return dataclasses.replace(right, alpha_gs=alpha)

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(transport_reference, "darboux_rotation", rotation)

    return patch


def _swapped_euler_angles() -> Patch:
    original = euler_reference.euler_angles_313

    def angles(g, dg):  # type: ignore[no-untyped-def]
        right = original(g, dg)
        return dataclasses.replace(
            right, phi=right.psi, psi=right.phi, phi_rate=right.psi_rate, psi_rate=right.phi_rate
        )

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(euler_reference, "euler_angles_313", angles)

    return patch


def _swapped_body_rate_formula() -> Patch:
    """omega_F with sin(psi) and cos(psi) exchanged in its first two components."""
    original = euler_reference.body_rates_313

    def rates(angles):  # type: ignore[no-untyped-def]
        return original(dataclasses.replace(angles, psi=np.pi / 2 - angles.psi))

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(euler_reference, "body_rates_313", rates)

    return patch


def _input_derivative(body: int, order: int) -> Patch:
    """Patch derivative ``order`` of the mothership (0) or the MAV (1) 1 % off, in every call."""

    def patch(monkeypatch: pytest.MonkeyPatch) -> None:
        for case in CASES.values():
            trajectory = compile_trajectory(case[body])
            right = type(trajectory).derivatives.__get__(trajectory)

            def derivatives(t, k, right=right):  # type: ignore[no-untyped-def]
                out = right(t, k)
                if k >= order:
                    out[order] *= 1.01
                return out

            monkeypatch.setattr(trajectory, "derivatives", derivatives)

    return patch


ERRORS: dict[str, Patch] = {
    "Q transposed in the transport path": _patch_transport(fault="q_transposed"),
    "G instead of Q in the returned r only": _returned_g_instead_of_q("position_gs"),
    "G instead of Q in the returned rho only": _returned_g_instead_of_q("relative_position_gs"),
    "Q transposed in the returned rotation": _transposed_rotation(),
    "r in place of rho": _patch_transport(fault="r_for_rho"),
    "Frenet components of omega used as GS components": _patch_transport(fault="omega_frenet"),
    "sign of torsion in use": _torsion_sign_in_use(),
    "sign of the mothership's torsion in the output": _scaled_series("mothership.torsion", -1.0),
    "sign of rbar's torsion in the output": _scaled_series("mav_relative.torsion", -1.0),
    "swapped Euler angle formulas (phi and psi)": _swapped_euler_angles(),
    "swapped Euler body-rate formula": _swapped_body_rate_formula(),
    "alpha without its (s kappa)' B term": _wrong_alpha("binormal term dropped"),
    "alpha with s kappa B' of the wrong sign": _wrong_alpha("sign"),
    "curvature 1e-6 off": _scaled_series("mothership.curvature"),
    "rbar's curvature 1e-6 off": _scaled_series("mav_relative.curvature"),
    "mothership speed 1e-6 off": _scaled_series("mothership.speed"),
    "rbar speed 1e-6 off": _scaled_series("mav_relative.speed"),
    "mothership a_N 1e-6 off": _scaled_series("mothership.normal_acceleration"),
    "mav speed (direct) 1e-6 off": _scaled_series("mav.speed.direct"),
    "mav speed (transport) 1e-6 off": _scaled_series("mav.speed.transport"),
    "mav a_N (direct) 1e-6 off": _scaled_series("mav.normal_acceleration.direct"),
    "mav a_N (transport) 1e-6 off": _scaled_series("mav.normal_acceleration.transport"),
    **{
        f"Euler {group} {name} 1e-6 off": _frame_field(f"frame_motion.{group}.{name}")
        for group in ("euler_angles", "euler_rates")
        for name in ("phi", "theta", "psi")
    },
    "Euler body rates 1e-6 off": _frame_field("frame_motion.euler_body_rates"),
    **{
        f"transport term {term} {'dropped' if sign == 0 else 'sign flipped'}": _patch_transport(
            term=term, sign=sign
        )
        for term in V_TERMS + A_TERMS
        for sign in (0.0, -1.0)
    },
    **{f"R^({k}) 1 % off": _input_derivative(0, k) for k in range(1, 5)},
    **{f"rbar^({k}) 1 % off": _input_derivative(1, k) for k in range(1, 4)},
}


@pytest.mark.parametrize("case", CASES)
def test_the_harness_without_an_error_is_consistent(case: str, monkeypatch: pytest.MonkeyPatch):
    _patch_transport()(monkeypatch)  # the test's own transport, without a fault
    report = _report(case)
    assert report.consistent, _failed(report)


NO_OP_ON_THE_HELIX = {
    "alpha without its (s kappa)' B term",
    "transport term alpha x rho dropped",
    "transport term alpha x rho sign flipped",
}
"""A circular helix has constant s kappa and s tau: alpha = 0, so these change nothing."""


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("error", ERRORS)
def test_an_injected_error_makes_the_report_inconsistent(
    case: str, error: str, monkeypatch: pytest.MonkeyPatch
):
    if case == "helix" and error in NO_OP_ON_THE_HELIX:
        pytest.skip("alpha = 0 on a circular helix: the error changes no number")
    ERRORS[error](monkeypatch)
    report = _report(case)
    assert not report.consistent, f"{error} passed on the {case}"
    assert _failed(report)


@pytest.mark.parametrize("n", [1, 2, 5, 1000, 40_000])
@pytest.mark.parametrize("error", ["R^(4) 1 % off", "rbar^(2) 1 % off"])
def test_a_one_percent_input_error_fails_at_any_grid_size(n, error, monkeypatch):
    # The stencils' h comes from each sample's own time scale, not from the grid;
    # 40 000 samples are two chunks, each checked on a strided subset.
    ERRORS[error](monkeypatch)
    mothership, mav, _ = CASES["report example"]
    t = np.linspace(0.1, 2.0 * np.pi, n)
    report = analyze(compile_trajectory(mothership), compile_trajectory(mav), t).consistency
    assert not report.consistent
