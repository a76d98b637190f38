"""The consistency report's types: agreements, flagged intervals, the report itself.

Frozen dataclasses, written once by :mod:`unsteady_frames.core.analysis` and
read by the encoders.  An :class:`Agreement` compares two series over the
samples where both are defined (max |x - y| as the Euclidean norm of the
vector difference, relative to max |y| of the reference), in the series'
own units; times are the grid's (T).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from unsteady_frames.core.frames.report import FrameReport
from unsteady_frames.core.names import Body, Reason


@dataclass(frozen=True)
class Agreement:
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
class FlaggedInterval:
    """A run of consecutive samples where something is undefined.

    Attributes
    ----------
    start, stop : float
        Times of the first and last affected sample (inclusive).
    reason : Reason
        Why (:data:`unsteady_frames.core.names.Reason`).
    body : Body
        The body it concerns (:data:`unsteady_frames.core.names.Body`).
    samples : int
        Number of affected samples.
    """

    start: float
    stop: float
    reason: Reason
    body: Body
    samples: int


@dataclass(frozen=True)
class BodyDerivatives:
    """The derivatives of one body the analysis consumed, against references.

    ``orders[k - 1]`` compares X^(k) with the reference from X^(k-1), computed
    as ``method`` says: ``complex_step`` (exact to rounding),
    ``central_difference`` or ``one_sided_difference``.
    """

    method: str
    orders: tuple[Agreement, ...] = field(metadata={"number_as": "order"})


class _Group:
    """A group of the report's comparisons: :meth:`comparisons` lists them in field order."""

    def comparisons(self) -> list[Agreement]:
        """Every comparison of the group (a body's orders, a dict's values, in turn)."""
        found: list[Agreement] = []
        for part in fields(self):  # type: ignore[arg-type]
            value = getattr(self, part.name)
            if isinstance(value, BodyDerivatives):
                found += value.orders
            elif isinstance(value, dict):
                found += value.values()
            else:
                found.append(value)
        return found


@dataclass(frozen=True)
class DerivativeChecks(_Group):
    """Every consumed input derivative, and the MAV's v and a, against the trajectories.

    Attributes
    ----------
    mothership : BodyDerivatives
        R' to R'''' (GS components).
    mav_relative : BodyDerivatives
        rbar' to rbar''' (Frenet components).
    mav_velocity, mav_acceleration : Agreement
        Direct v and a against central differences of r(t +- h), t +- 2h,
        r composed from R, R', R'' and rbar at those times.
    """

    mothership: BodyDerivatives
    mav_relative: BodyDerivatives
    mav_velocity: Agreement
    mav_acceleration: Agreement


@dataclass(frozen=True)
class Identities(_Group):
    """Identities between returned fields (see :mod:`unsteady_frames.core.identities`).

    ``frenet_serret`` is keyed by ``mothership`` and ``mav_relative``;
    ``speed`` and ``acceleration_components`` by ``mothership``,
    ``mav_relative``, ``mav_transport`` and ``mav_direct``.
    """

    frenet_serret: dict[str, Agreement]
    speed: dict[str, Agreement]
    acceleration_components: dict[str, Agreement]
    relative_position: Agreement
    euler_rotation: Agreement
    euler_body_rates: Agreement


@dataclass(frozen=True)
class ConsistencyReport:
    """The evidence that the numbers are right.

    velocity, acceleration : Agreement
        Transport theorem vs direct differentiation (reference).
    angular_velocity : Agreement
        Euler-rate omega vs Darboux omega (reference).
    position : Agreement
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
    degenerate : list of FlaggedInterval
    warnings : list of str
    frame : FrameReport or None
        The frame used and how its two derivative paths were compared, when it is
        not Frenet (left out of the plain form when None).
    """

    velocity: Agreement
    acceleration: Agreement
    angular_velocity: Agreement
    position: Agreement
    derivatives: DerivativeChecks
    identities: Identities
    orthonormality: Orthonormality
    tolerance: float
    consistent: bool
    degenerate: list[FlaggedInterval] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    frame: FrameReport | None = field(default=None, metadata={"omit_none": True})
