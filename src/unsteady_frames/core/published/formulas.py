"""The report's velocity and acceleration, with any of its formula errors left in.

Reproduces the report's MATLAB (``000_a99d0007fcc1e900.txt``, parts 4 to 6)
on purpose, error by error; math.md section 8 says why each is wrong.  A
variant is the set of error names left in
(:data:`unsteady_frames.core.published.errors.FORMULA_ERRORS`):

- ``transpose``: ``M = G`` (rows T, N, B) where the corrected method has
  ``M = Q`` (columns); ``rho_M = M rbar`` and ``r_M = R + rho_M``.
- ``full_position``: ``alpha x r_M`` and ``omega x (omega x r_M)`` in the
  acceleration, where the corrected method has ``rho_M``.
- ``euler_atan``: the report's angles ``phi = atan(G13 / -G23)``,
  ``theta = atan(sqrt(1 - G33^2) / G33)``, ``psi = atan(G31 / G32)``;
  fixed, the 3-1-3 angles of G from atan2 (math.md section 6).
- ``omega_components``: ``w = wbf``, the body rates from those angles,
  used as GS components; fixed, ``w = Q wbf``.

With every error fixed this is the corrected method computed the long way
(omega from Euler rates, alpha by differentiating it), which agrees with
:mod:`core.kinematics.transport_reference` and :mod:`core.kinematics.direct_reference` to rounding.

Both approaches are computed as the report does: the transport theorem
(its section V) with ``w`` and ``alpha = w'``, and the direct derivative of
``r_M`` (its section VI).  The MATLAB differentiates symbolically; here the
same derivatives are exact by jet arithmetic (:mod:`unsteady_frames.core.jets`).  Every
derivative of an ``atan(y / x)`` is written ``(x y' - y x') / (x^2 + y^2)``,
equal to MATLAB's ``u' / (1 + u^2)`` with ``u = y / x`` wherever ``x != 0``;
where ``x = 0`` the report's expression is 0/0 and the sample is undefined.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import jets, vec
from unsteady_frames.core.degeneracy import EULER_SINE_TOL, BoolArray
from unsteady_frames.core.kinematics.direct_reference import frame_jet
from unsteady_frames.core.published.errors import FORMULA_ERRORS
from unsteady_frames.core.trajectory import FloatArray

_NAMES = frozenset(e.name for e in FORMULA_ERRORS)


@dataclass(frozen=True)
class PublishedKinematics:
    """The report's series for one variant, at N samples; GS components as the report claims.

    Every array is finite; entries where ``defined`` is False are 0 and mean
    nothing (the caller masks them).

    Attributes
    ----------
    errors : frozenset of str
        The errors left in.
    relative_position, position : ndarray, shape (N, 3)
        ``rho_M = M rbar`` and ``r_M = R + rho_M`` (M = G with ``transpose``, else Q).
    euler_phi, euler_theta, euler_psi : ndarray, shape (N,)
        The angles the variant uses, rad.
    euler_phi_rate, euler_theta_rate, euler_psi_rate : ndarray, shape (N,)
        Their exact time derivatives, rad/time.
    body_rates : ndarray, shape (N, 3)
        ``wbf`` from those angles and rates (Frenet components, if the angles were G's).
    angular_velocity, angular_acceleration : ndarray, shape (N, 3)
        The ``w`` and ``alpha = w'`` used in the transport theorem, rad/time and rad/time^2.
    velocity_transport, acceleration_transport : ndarray, shape (N, 3)
        v and a by the report's section V.
    velocity_direct, acceleration_direct : ndarray, shape (N, 3)
        r_M' and r_M'' (the report's section VI).
    defined : ndarray of bool, shape (N,)
        Where the variant's formulas are defined: its atan quotients do not
        divide by zero, and sin(theta) > EULER_SINE_TOL (the body-rate
        formula is singular where B is parallel to k).
    """

    errors: frozenset[str]
    relative_position: FloatArray
    position: FloatArray
    euler_phi: FloatArray
    euler_theta: FloatArray
    euler_psi: FloatArray
    euler_phi_rate: FloatArray
    euler_theta_rate: FloatArray
    euler_psi_rate: FloatArray
    body_rates: FloatArray
    angular_velocity: FloatArray
    angular_acceleration: FloatArray
    velocity_transport: FloatArray
    acceleration_transport: FloatArray
    velocity_direct: FloatArray
    acceleration_direct: FloatArray
    defined: BoolArray


def _rate_jet(jet: FloatArray) -> FloatArray:
    """Jet of the derivative, ``out[k] = (k + 1) jet[k + 1]``, for the report's ``diff`` calls.

    A helper of the formulas that reproduce the report's errors on purpose.
    """
    factors = np.arange(1, jet.shape[0], dtype=np.float64)
    return jet[1:] * factors.reshape((-1,) + (1,) * (jet.ndim - 1))


def _sin_cos_jet(angle: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Order-1 jets of sin and cos of an angle jet (>= 2, N), for the report's body rates.

    A helper of the formulas that reproduce the report's errors on purpose.
    """
    sin0, cos0 = np.sin(angle[0]), np.cos(angle[0])
    return np.stack([sin0, cos0 * angle[1]]), np.stack([cos0, -sin0 * angle[1]])


def _angle_jet(y: FloatArray, x: FloatArray, quotient: bool) -> tuple[FloatArray, BoolArray]:
    """Order-2 jet of ``atan(y / x)`` (the report's, with ``quotient``) or ``atan2(y, x)``.

    Reproduces the report's ``atan`` of a quotient on purpose when
    ``quotient`` is True: its value lies in (-pi/2, pi/2) whatever the
    quadrant, and it is undefined where ``x = 0``.

    Parameters
    ----------
    y, x : ndarray, shape (3, N)
        Order-2 scalar jets.

    Returns
    -------
    jet : ndarray, shape (3, N)
        The angle and its normalised Taylor coefficients, rad.
    defined : ndarray of bool, shape (N,)
    """
    radius2 = x[0] ** 2 + y[0] ** 2
    defined = (x[0] != 0.0) if quotient else (radius2 > 0.0)
    safe_x = np.where(defined, x[0], 1.0)
    value = np.arctan(y[0] / safe_x) if quotient else np.arctan2(y[0], x[0])
    numerator = jets.mul(x[:2], _rate_jet(y)) - jets.mul(y[:2], _rate_jet(x))
    denominator = jets.mul(x[:2], x[:2]) + jets.mul(y[:2], y[:2])
    denominator[0] = np.where(radius2 > 0.0, denominator[0], 1.0)
    rate = jets.mul(numerator, jets.reciprocal(denominator))
    return np.stack([value, rate[0], rate[1] / 2.0]), defined


def _matrix_times(matrix: FloatArray, vector: FloatArray) -> FloatArray:
    """Jet of ``M x`` for a matrix jet (K+1, N, 3, 3) and a vector jet (K+1, N, 3).

    With M = G it reproduces the report's ``G rbar`` (error 1) on purpose.
    """
    out = np.zeros(vector.shape)
    for k in range(vector.shape[0]):  # Cauchy product: sum over i + j = k of M_i x_j
        for i in range(k + 1):
            out[k] += vec.columns_times(matrix[i], vector[k - i])
    return out


def _euler_jets(
    g: FloatArray, published: bool
) -> tuple[tuple[FloatArray, FloatArray, FloatArray], BoolArray]:
    """Order-2 jets of (phi, theta, psi) from G's jet (3, N, 3, 3), and where defined.

    ``published``: the report's angles, reproduced on purpose: ``atan(G13 / -G23)``,
    ``atan(sqrt(1 - G33^2) / G33)``, ``atan(G31 / G32)`` (the 3-1-3 angles of G^T,
    quadrant lost).  Otherwise the 3-1-3 angles of G from atan2 (math.md section 6).
    """

    def entry(i: int, j: int) -> FloatArray:  # G_ij, 1-based as in the report
        return g[:, :, i - 1, j - 1]

    g31, g32, g33 = entry(3, 1), entry(3, 2), entry(3, 3)
    if published:
        sin_theta_squared = -jets.mul(g33, g33)
        sin_theta_squared[0] += 1.0
    else:
        sin_theta_squared = jets.mul(g31, g31) + jets.mul(g32, g32)
    regular = np.sqrt(np.maximum(sin_theta_squared[0], 0.0)) > EULER_SINE_TOL
    sin_theta_squared[:, ~regular] = np.array([1.0, 0.0, 0.0])[:, None]
    sin_theta = jets.sqrt(sin_theta_squared)
    if published:
        phi, phi_ok = _angle_jet(entry(1, 3), -entry(2, 3), quotient=True)
        theta, theta_ok = _angle_jet(sin_theta, g33, quotient=True)
        psi, psi_ok = _angle_jet(g31, g32, quotient=True)
    else:
        phi, phi_ok = _angle_jet(g31, -g32, quotient=False)
        theta, theta_ok = _angle_jet(sin_theta, g33, quotient=False)
        psi, psi_ok = _angle_jet(entry(1, 3), entry(2, 3), quotient=False)
    return (phi, theta, psi), regular & phi_ok & theta_ok & psi_ok


def _body_rates_jet(phi: FloatArray, theta: FloatArray, psi: FloatArray) -> FloatArray:
    """Order-1 jet (2, N, 3) of the report's ``wbf`` (the 3-1-3 body-rate formula).

    ``wbf = (phi' sin(theta) sin(psi) + theta' cos(psi),
             phi' sin(theta) cos(psi) - theta' sin(psi),
             phi' cos(theta) + psi')``, the formula of its MATLAB (its text has
    sin(psi) in the second component, a typo the code does not share).  Fed
    with the report's angles it reproduces the report's omega on purpose.
    """
    phi_rate, theta_rate, psi_rate = _rate_jet(phi), _rate_jet(theta), _rate_jet(psi)
    sin_theta, cos_theta = _sin_cos_jet(theta)
    sin_psi, cos_psi = _sin_cos_jet(psi)
    phi_sin_theta = jets.mul(phi_rate, sin_theta)
    return np.stack(
        [
            jets.mul(phi_sin_theta, sin_psi) + jets.mul(theta_rate, cos_psi),
            jets.mul(phi_sin_theta, cos_psi) - jets.mul(theta_rate, sin_psi),
            jets.mul(phi_rate, cos_theta) + psi_rate,
        ],
        axis=-1,
    )


class FrameParts:
    """The mothership's frame jets and both Euler variants, computed once per grid.

    Everything of :func:`published_kinematics` that depends on R alone: the
    jets of Q and G, and, per angle variant (the report's atan angles,
    reproduced on purpose, or the corrected ones), the body-rate jet and
    where it is defined.  The ablation's variants on one grid share it.

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R and its first four derivatives, GS components, where the frame is defined.
    """

    def __init__(self, mothership: FloatArray) -> None:
        frame = frame_jet(mothership, order=2)
        self.q = np.stack([frame.tangent, frame.normal, frame.binormal], axis=-1)  # (3, N, 3, 3)
        self.g = np.swapaxes(self.q, -1, -2)
        self._euler: dict[bool, tuple[tuple[FloatArray, FloatArray, FloatArray], BoolArray]] = {}
        self._rates: dict[bool, FloatArray] = {}
        self._rates_gs: dict[bool, FloatArray] = {}
        self._rho: dict[tuple[int, bool], tuple[FloatArray, FloatArray]] = {}

    def euler(self, published: bool) -> tuple[tuple[FloatArray, FloatArray, FloatArray], BoolArray]:
        """Angle jets and where defined; ``published`` reproduces the report's on purpose."""
        if published not in self._euler:
            with np.errstate(all="ignore"):
                self._euler[published] = _euler_jets(self.g, published)
        return self._euler[published]

    def body_rates(self, published: bool) -> FloatArray:
        """Return the ``wbf`` jet (2, N, 3) of the angles, 0 where undefined (on purpose)."""
        if published not in self._rates:
            (phi, theta, psi), defined = self.euler(published)
            with np.errstate(all="ignore"):
                wbf = _body_rates_jet(phi, theta, psi)
            self._rates[published] = np.where(defined[None, :, None], wbf, 0.0)
        return self._rates[published]

    def relative_position(self, rbar: FloatArray, transpose: bool) -> FloatArray:
        """Jet (3, N, 3) of ``M rbar``: M = G reproduces the report's error 1 on purpose.

        ``rbar`` is (3, N, 3), rbar to rbar''; cached per array (kept alive here).
        """
        key = (id(rbar), transpose)
        if key not in self._rho:
            m = self.g if transpose else self.q
            self._rho[key] = (rbar, _matrix_times(m, jets.from_derivatives(rbar[:3])))
        return self._rho[key][1]

    def body_rates_gs(self, published: bool) -> FloatArray:
        """``Q wbf`` (jet (2, N, 3)): :meth:`body_rates` mapped to GS components."""
        if published not in self._rates_gs:
            self._rates_gs[published] = _matrix_times(self.q[:2], self.body_rates(published))
        return self._rates_gs[published]


def published_kinematics(
    mothership: FloatArray,
    rbar: FloatArray,
    errors: Collection[str],
    *,
    parts: FrameParts | None = None,
) -> PublishedKinematics:
    """Compute the report's r, v and a with the named errors left in, reproduced on purpose.

    Parameters
    ----------
    mothership : ndarray, shape (5, N, 3)
        R to R'''' in GS components, at samples where the mothership's
        Frenet frame is defined (the caller substitutes a regular sample
        elsewhere, as the corrected path does).
    rbar : ndarray, shape (3, N, 3)
        rbar, rbar', rbar'' in Frenet components (as the report reads them:
        the caller chooses the data reading).
    errors : collection of str
        Names from :data:`unsteady_frames.core.published.errors.FORMULA_ERRORS` to leave in;
        all four is the report as published, none the corrected method.
    parts : FrameParts, optional
        ``FrameParts(mothership)``, shared by calls on the same grid.

    Raises
    ------
    ValueError
        An unknown error name.
    """
    chosen = frozenset(errors)
    unknown = sorted(chosen - _NAMES)
    if unknown:
        raise ValueError(f"Unknown error names {unknown}; expected some of {sorted(_NAMES)}.")
    if parts is None:
        parts = FrameParts(mothership)
    q, g = parts.q, parts.g
    m = g if "transpose" in chosen else q

    atan = "euler_atan" in chosen
    (phi, theta, psi), defined = parts.euler(atan)
    wbf = parts.body_rates(atan)
    w = wbf if "omega_components" in chosen else parts.body_rates_gs(atan)
    omega, alpha = w[0], w[1]  # jet order 1: alpha = w'

    rho_jet = parts.relative_position(rbar, "transpose" in chosen)
    r_jet = jets.from_derivatives(mothership[:3]) + rho_jet
    direct = jets.to_derivatives(r_jet)

    rho = rho_jet[0]
    m_rbar_rate = vec.columns_times(m[0], rbar[1])
    m_rbar_acceleration = vec.columns_times(m[0], rbar[2])
    lever = direct[0] if "full_position" in chosen else rho
    velocity = mothership[1] + m_rbar_rate + vec.cross(omega, rho)
    acceleration = (
        mothership[2]
        + m_rbar_acceleration
        + vec.cross(alpha, lever)
        + vec.cross(2.0 * omega, m_rbar_rate)
        + vec.cross(omega, vec.cross(omega, lever))
    )

    def clean(values: FloatArray) -> FloatArray:
        shape = defined.shape + (1,) * (values.ndim - 1)
        return np.where(defined.reshape(shape), values, 0.0)

    angle_rates = [_rate_jet(a)[0] for a in (phi, theta, psi)]
    return PublishedKinematics(
        errors=chosen,
        relative_position=rho,
        position=direct[0],
        euler_phi=clean(phi[0]),
        euler_theta=clean(theta[0]),
        euler_psi=clean(psi[0]),
        euler_phi_rate=clean(angle_rates[0]),
        euler_theta_rate=clean(angle_rates[1]),
        euler_psi_rate=clean(angle_rates[2]),
        body_rates=clean(wbf[0]),
        angular_velocity=clean(omega),
        angular_acceleration=clean(alpha),
        velocity_transport=clean(velocity),
        acceleration_transport=clean(acceleration),
        velocity_direct=direct[1],
        acceleration_direct=direct[2],
        defined=defined,
    )
