"""The result object of one analysis: every series and the consistency report.

Conventions
-----------
- Scalars have shape ``(N,)``, vectors ``(N, 3)``, matrices ``(N, 3, 3)``.
- Series that can be undefined are ``numpy.ma.MaskedArray``; a masked entry
  means "undefined at this sample" (``.tolist()`` gives ``None`` there).  The
  underlying data at masked entries is 0, never NaN or inf.  A masked vector
  is masked in all three components.
- Units: lengths and times are the user's; velocities are length/time,
  accelerations length/time^2, angles rad, angular rates rad/time.
- Components: ``*_gs`` vectors are in ground-station (GS) components;
  ``*_frenet`` in the mothership's Frenet frame (along T, N, B).  The
  :class:`CurveKinematics` vectors are in the components of the space the
  curve lives in (GS for the mothership, Frenet for ``mav_relative``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.trajectory import FloatArray

Masked = np.ma.MaskedArray


@dataclass(frozen=True)
class CurveKinematics:
    """Frenet frame and intrinsic kinematics of one curve X(t) (math.md section 2).

    Attributes
    ----------
    position, velocity, acceleration : MaskedArray, shape (N, 3)
        X, X', X'' in the curve's own components; masked only where the
        trajectory is not finite (e.g. log(t) at t = 0).
    speed : MaskedArray, shape (N,)
        |X'|.
    tangential_acceleration : MaskedArray, shape (N,)
        a_T = (X' . X'') / |X'|; masked where the speed is zero.
    normal_acceleration : MaskedArray, shape (N,)
        a_N = |X' x X''| / |X'|; masked where the speed is zero.
    curvature, torsion : MaskedArray, shape (N,)
        kappa (1/length) and tau (1/length); masked where the frame is undefined.
    tangent, normal, binormal : MaskedArray, shape (N, 3)
        T, N, B unit vectors in the curve's own components.
    """

    position: Masked
    velocity: Masked
    acceleration: Masked
    speed: Masked
    tangential_acceleration: Masked
    normal_acceleration: Masked
    curvature: Masked
    torsion: Masked
    tangent: Masked
    normal: Masked
    binormal: Masked


@dataclass(frozen=True)
class MotionKinematics:
    """Speed, tangential and normal acceleration of a motion given by v and a.

    Attributes
    ----------
    speed, tangential_acceleration, normal_acceleration : MaskedArray, shape (N,)
        |v|, (v . a)/|v| and |v x a|/|v|.
    """

    speed: Masked
    tangential_acceleration: Masked
    normal_acceleration: Masked


@dataclass(frozen=True)
class MavKinematics:
    """The MAV seen from the ground station, all vectors in GS components.

    Attributes
    ----------
    position_gs : MaskedArray, shape (N, 3)
        r = R + Q rbar.
    relative_position_gs : MaskedArray, shape (N, 3)
        rho = Q rbar, the MAV relative to the mothership.
    velocity_transport_gs, acceleration_transport_gs : MaskedArray, shape (N, 3)
        v and a from the transport theorem (math.md section 4).
    velocity_direct_gs, acceleration_direct_gs : MaskedArray, shape (N, 3)
        v and a from differentiating r(t) directly (math.md section 5).
    intrinsic_transport, intrinsic_direct : MotionKinematics
        Speed, a_T and a_N of each pair (v, a).
    """

    position_gs: Masked
    relative_position_gs: Masked
    velocity_transport_gs: Masked
    velocity_direct_gs: Masked
    acceleration_transport_gs: Masked
    acceleration_direct_gs: Masked
    intrinsic_transport: MotionKinematics
    intrinsic_direct: MotionKinematics


@dataclass(frozen=True)
class FrameMotion:
    """Motion of the mothership's Frenet frame.

    Attributes
    ----------
    rotation_g : MaskedArray, shape (N, 3, 3)
        G = Q^T, rows T, N, B: maps GS components to Frenet components.
    angular_velocity_darboux_gs : MaskedArray, shape (N, 3)
        omega = s tau T + s kappa B, rad/time, GS components.
    angular_velocity_euler_gs : MaskedArray, shape (N, 3)
        Q omega_F with omega_F from the 3-1-3 Euler rates; masked where the
        Euler angles are singular.
    angular_velocity_frenet : MaskedArray, shape (N, 3)
        omega_F = (s tau, 0, s kappa), Frenet components.
    angular_acceleration_gs : MaskedArray, shape (N, 3)
        alpha = (s tau)' T + (s kappa)' B, rad/time^2, GS components.
    euler_phi, euler_theta, euler_psi : MaskedArray, shape (N,)
        3-1-3 angles of G = R3(psi) R1(theta) R3(phi), rad; phi and psi are
        masked where sin(theta) is zero, theta only where the frame is.
    euler_phi_rate, euler_theta_rate, euler_psi_rate : MaskedArray, shape (N,)
        Their time derivatives, rad/time, exact (from G'); masked where the
        angles are singular.
    angular_velocity_euler_frenet : MaskedArray, shape (N, 3)
        omega_F from the Euler rates (the body rates), Frenet components; it
        must equal ``angular_velocity_frenet``.
    """

    rotation_g: Masked
    angular_velocity_darboux_gs: Masked
    angular_velocity_euler_gs: Masked
    angular_velocity_frenet: Masked
    angular_acceleration_gs: Masked
    euler_phi: Masked
    euler_theta: Masked
    euler_psi: Masked
    euler_phi_rate: Masked
    euler_theta_rate: Masked
    euler_psi_rate: Masked
    angular_velocity_euler_frenet: Masked


@dataclass(frozen=True)
class Comparison:
    """Agreement of two series over the samples where both are defined.

    Attributes
    ----------
    max_abs : float
        max |x - y| over samples (Euclidean norm for vectors).
    max_rel : float
        max |x - y| / max |y|, with y the reference.
    rms : float
        Root mean square of |x - y|.
    at_time : float or None
        Time of the largest |x - y|; None when no sample was compared.
    tolerance : float
        The max_rel bound used for the verdict.
    passed : bool
        ``max_rel <= tolerance``.
    samples : int
        Number of samples compared.
    """

    max_abs: float
    max_rel: float
    rms: float
    at_time: float | None
    tolerance: float
    passed: bool
    samples: int


@dataclass(frozen=True)
class Orthonormality:
    """How far Q is from a proper rotation over the defined samples.

    ``max_deviation`` is max |Q^T Q - I| (entrywise); ``det_min`` and
    ``det_max`` bound det Q, which must be 1.
    """

    max_deviation: float
    det_min: float
    det_max: float
    tolerance: float
    passed: bool


@dataclass(frozen=True)
class DegenerateInterval:
    """A run of consecutive samples where something is undefined.

    Attributes
    ----------
    start, stop : float
        Times of the first and last affected sample (inclusive).
    reason : str
        ``"zero_speed"``, ``"zero_curvature"`` or ``"euler_singularity"``.
    body : str
        The curve it concerns: ``"mothership"``, ``"mav_relative"`` or ``"mav"``.
    samples : int
        Number of affected samples.
    """

    start: float
    stop: float
    reason: str
    body: str
    samples: int


@dataclass(frozen=True)
class BodyDerivatives:
    """The derivatives of one body the analysis consumed, against references.

    Attributes
    ----------
    method : str
        How the references were computed: ``complex_step`` (exact to
        rounding), ``central_difference`` or ``one_sided_difference``.
    orders : tuple of Comparison
        ``orders[k - 1]`` compares X^(k) with the reference from X^(k-1).
    """

    method: str
    orders: tuple[Comparison, ...]


@dataclass(frozen=True)
class DerivativeChecks:
    """Every consumed input derivative, and the MAV's v and a, against the trajectories.

    Attributes
    ----------
    mothership : BodyDerivatives
        R' to R'''' (GS components).
    mav_relative : BodyDerivatives
        rbar' to rbar''' (Frenet components).
    mav_velocity, mav_acceleration : Comparison
        Direct v and a against central differences of r(t +- h), t +- 2h,
        r composed from R, R', R'' and rbar at those times.
    """

    mothership: BodyDerivatives
    mav_relative: BodyDerivatives
    mav_velocity: Comparison
    mav_acceleration: Comparison

    def comparisons(self) -> list[Comparison]:
        """Every comparison of the group."""
        return [
            *self.mothership.orders,
            *self.mav_relative.orders,
            self.mav_velocity,
            self.mav_acceleration,
        ]


@dataclass(frozen=True)
class Identities:
    """Identities between returned fields (see :mod:`core.identities`).

    ``frenet_serret`` is keyed by ``mothership`` and ``mav_relative``;
    ``speed`` and ``acceleration_components`` by ``mothership``,
    ``mav_relative``, ``mav_transport`` and ``mav_direct``.
    """

    frenet_serret: dict[str, Comparison]
    speed: dict[str, Comparison]
    acceleration_components: dict[str, Comparison]
    relative_position: Comparison
    euler_rotation: Comparison
    euler_body_rates: Comparison

    def comparisons(self) -> list[Comparison]:
        """Every comparison of the group."""
        return [
            *self.frenet_serret.values(),
            *self.speed.values(),
            *self.acceleration_components.values(),
            self.relative_position,
            self.euler_rotation,
            self.euler_body_rates,
        ]


@dataclass(frozen=True)
class ConsistencyReport:
    """The evidence that the numbers are right.

    velocity, acceleration : Comparison
        Transport theorem vs direct differentiation (reference).
    angular_velocity : Comparison
        Euler-rate omega vs Darboux omega (reference).
    position : Comparison
        Returned r vs the position of the direct path's own jet (reference).
    derivatives : DerivativeChecks
        Consumed input derivatives and the MAV's v and a vs the trajectories.
    identities : Identities
        Returned fields vs each other and independent jets.
    orthonormality : Orthonormality
    tolerance : float
        Relative tolerance of the exact comparisons.
    consistent : bool
        Every comparison passed.
    degenerate : list of DegenerateInterval
    warnings : list of str
    """

    velocity: Comparison
    acceleration: Comparison
    angular_velocity: Comparison
    position: Comparison
    derivatives: DerivativeChecks
    identities: Identities
    orthonormality: Orthonormality
    tolerance: float
    consistent: bool
    degenerate: list[DegenerateInterval] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class AnalysisResult:
    """Everything one analysis computes, on one time grid.

    Attributes
    ----------
    time : ndarray, shape (N,)
    mothership : CurveKinematics
        R(t), GS components.
    mav_relative : CurveKinematics
        rbar(t) as a curve in the mothership's frame, Frenet components.
    mav : MavKinematics
    frame_motion : FrameMotion
    consistency : ConsistencyReport
    warnings : list of str
        About the fitted inputs, one message each: a fit that explains
        too little of its data, a degree too low for the derivatives a body
        feeds, a derivative whose 1-sigma band is wide
        (:func:`core.analysis.fit_warnings`); empty when both bodies are
        expressions.  The checks' own caveats are in ``consistency.warnings``.
    """

    time: FloatArray
    mothership: CurveKinematics
    mav_relative: CurveKinematics
    mav: MavKinematics
    frame_motion: FrameMotion
    consistency: ConsistencyReport
    warnings: list[str] = field(default_factory=list)
