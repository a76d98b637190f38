"""The result object of one analysis: every series and the consistency report.

Conventions
-----------
- Series are declared in :mod:`unsteady_frames.core.catalogue` and named by their JSON path
  (``mav.velocity.direct``).  A :class:`SeriesStore` holds one plain float64
  array per series, shape ``(N, *spec.shape)``, and one boolean validity mask
  per mask group (:data:`unsteady_frames.core.catalogue.MASKS`), all allocated once for the
  grid and written chunk by chunk.
- Where a series is undefined its data is 0 (never NaN or inf) and its
  mask is False; JSON writes null there, CSV an empty cell.
- Units: lengths and times are the user's (L, T); the catalogue gives each
  series' unit.
- ``result.mav.velocity.direct`` (attribute access by path) gives a
  ``numpy.ma.MaskedArray`` view for callers that want one; the hot path uses
  :meth:`SeriesStore.data` and :meth:`SeriesStore.valid_rows`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from unsteady_frames.core import kernels
from unsteady_frames.core.catalogue import BY_NAME, CATALOGUE, GROUPS, MaskName, mask_names
from unsteady_frames.core.frames.report import FrameReport
from unsteady_frames.core.names import Body, Reason
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

Masked = np.ma.MaskedArray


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

    Attributes
    ----------
    method : str
        How the references were computed: ``complex_step`` (exact to
        rounding), ``central_difference`` or ``one_sided_difference``.
    orders : tuple of Agreement
        ``orders[k - 1]`` compares X^(k) with the reference from X^(k-1).
    """

    method: str
    orders: tuple[Agreement, ...] = field(metadata={"number_as": "order"})


@dataclass(frozen=True)
class DerivativeChecks:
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

    def comparisons(self) -> list[Agreement]:
        """Every comparison of the group."""
        return [
            *self.mothership.orders,
            *self.mav_relative.orders,
            self.mav_velocity,
            self.mav_acceleration,
        ]


@dataclass(frozen=True)
class Identities:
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

    def comparisons(self) -> list[Agreement]:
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


@dataclass(frozen=True)
class NonFinite:
    """Defined samples of one series that are not finite (the expressions overflow).

    Attributes
    ----------
    first : int
        Index of the first such sample.
    count : int
        How many there are.
    """

    first: int
    count: int


def _layout() -> tuple[list[tuple[str, tuple[int, ...], int, int]], int]:
    """Return each series' place in the store's buffer, in numbers per sample, and the total."""
    layout = []
    start = 0
    for spec in CATALOGUE:
        width = 1
        for extent in spec.shape:
            width *= extent
        layout.append((spec.name, spec.shape, start, start + width))
        start += width
    return layout, start


_LAYOUT, _WIDTH = _layout()


def _zeros_in_small_pages(count: int) -> FloatArray:
    """Return ``np.zeros(count)`` backed by ordinary pages, not transparent huge pages.

    numpy advises the kernel to back large arrays with huge pages.  On the
    development machine the first use of 800 MB of them cost 0.8 to 1.9 s of
    system time (the kernel compacting memory to find 2 MiB pages) against
    0.26 s for ordinary pages; the store is written once, front to back, so
    huge pages buy it nothing.  numpy's switch is private: without it this is
    plain ``np.zeros``.
    """
    advise = getattr(getattr(np, "_core", None), "multiarray", None)
    switch = getattr(advise, "_set_madvise_hugepage", None)
    if switch is None:
        return np.zeros(count)
    previous = switch(False)
    try:
        return np.zeros(count)
    finally:
        switch(previous)


_MASK_NAMES = mask_names()


class SeriesStore:
    """Every series of the catalogue on one grid: plain arrays, one mask per group.

    Parameters
    ----------
    size : int
        Samples N; every array is allocated once, zeroed, for all of them.
    """

    def __init__(self, size: int) -> None:
        self.size = size
        self.buffer: FloatArray = _zeros_in_small_pages(size * _WIDTH)
        """Every series, one after the other (one allocation; each series C-contiguous)."""
        self.arrays: dict[str, FloatArray] = {
            name: self.buffer[size * start : size * stop].reshape(size, *shape)
            for name, shape, start, stop in _LAYOUT
        }
        block = np.zeros((len(_MASK_NAMES), size), dtype=bool)
        self.masks: dict[MaskName, BoolArray] = {
            name: block[i] for i, name in enumerate(_MASK_NAMES)
        }
        self.non_finite: dict[str, NonFinite] = {}
        self.verified_finite = 0
        """Samples whose every series a compiled kernel found finite as it wrote them."""

    def window(self, offset: int, size: int) -> SeriesStore:
        """Return the samples ``offset`` to ``offset + size`` as a store of views (no copy)."""
        view = SeriesStore.__new__(SeriesStore)
        view.size = size
        view.arrays = {name: a[offset : offset + size] for name, a in self.arrays.items()}
        view.masks = {name: m[offset : offset + size] for name, m in self.masks.items()}
        view.buffer = np.zeros(0)  # a window has no buffer of its own
        view.non_finite = {}
        view.verified_finite = 0
        return view

    def data(self, name: str) -> FloatArray:
        """Return the series ``name``, shape (N, *shape), 0 where undefined."""
        return self.arrays[name]

    def valid(self, name: str) -> BoolArray:
        """Return where the series ``name`` is defined, shape (N,)."""
        return self.masks[BY_NAME[name].mask]

    def valid_rows(self, name: str) -> BoolArray | None:
        """Return the mask of undefined samples of ``name``, shape (N,); None if none is."""
        undefined = ~self.valid(name)
        return undefined if undefined.any() else None

    def masked(self, name: str) -> np.ma.MaskedArray:
        """Return the series as a MaskedArray view (masked where undefined), for old callers."""
        data = self.arrays[name]
        valid = self.valid(name)
        if valid.all():
            return data.view(np.ma.MaskedArray)
        shape = valid.shape + (1,) * (data.ndim - 1)
        mask = np.broadcast_to(~valid.reshape(shape), data.shape)
        return np.ma.MaskedArray(data, mask=mask, copy=False)

    def write(
        self, offset: int, arrays: dict[str, FloatArray], masks: dict[MaskName, BoolArray]
    ) -> None:
        """Write one chunk at ``offset``: every series and mask, 0 where undefined.

        Call :meth:`find_non_finite` once every chunk is written.
        """
        everywhere = {}
        for name, valid in masks.items():
            self.masks[name][offset : offset + valid.shape[0]] = valid
            everywhere[name] = bool(valid.all())
        for spec in CATALOGUE:
            values = arrays[spec.name]
            stop = offset + values.shape[0]
            target = self.arrays[spec.name][offset:stop]
            valid = masks[spec.mask]
            if everywhere[spec.mask]:
                target[...] = values
            else:  # 0 where undefined, also in a store reused chunk after chunk
                rows = valid.reshape(valid.shape + (1,) * len(spec.shape))
                np.copyto(target, values, where=rows)
                np.copyto(target, 0.0, where=~rows)

    def find_non_finite(self, block: int = 1 << 20) -> dict[str, NonFinite]:
        """Record the defined samples that are not finite, per series (:class:`NonFinite`).

        Undefined samples hold 0, so any non-finite number in the buffer is a
        defined one: the buffer is scanned a ``block`` of numbers at a time, and
        only a block with one is searched series by series.
        """
        if self.verified_finite == self.size:  # the kernels looked at every number
            return self.non_finite
        flat = self.buffer
        if kernels.backend() == "numba":  # one compiled pass, no temporaries
            from unsteady_frames.core.kinematics.comparison_kernel import all_finite

            if all_finite(flat):
                return self.non_finite
        elif all(np.isfinite(flat[i : i + block]).all() for i in range(0, flat.size, block)):
            return self.non_finite
        for spec in CATALOGUE:
            data = self.arrays[spec.name]
            finite = np.isfinite(data.reshape(self.size, -1)).all(axis=1)
            if not finite.all():
                bad = np.flatnonzero(~finite)
                self.non_finite[spec.name] = NonFinite(int(bad[0]), int(bad.size))
        return self.non_finite


class SeriesView:
    """The series under one path prefix, by attribute: ``result.mav.velocity.direct``.

    A leaf is a ``numpy.ma.MaskedArray`` view of the store (masked where
    undefined); an inner node is another :class:`SeriesView`.
    """

    def __init__(self, store: SeriesStore, prefix: tuple[str, ...]) -> None:
        self._store = store
        self._prefix = prefix

    def __getattr__(self, name: str) -> Any:
        """Return the series or subgroup ``name`` under this prefix."""
        path = (*self._prefix, name)
        key = ".".join(path)
        if key in BY_NAME:
            return self._store.masked(key)
        if path in GROUPS:
            return SeriesView(self._store, path)
        raise AttributeError(f"No series or group {key!r} in the catalogue")

    def approach(self, way: str) -> SeriesView:
        """Return the leaves named ``way`` of each subgroup: ``mav.approach("direct").speed``.

        ``way`` is ``transport`` or ``direct``; the view's attribute ``speed``
        is ``mav.speed.direct``, and so on.
        """
        return _ApproachView(self._store, self._prefix, way)

    def names(self) -> Iterator[str]:
        """Yield the names of the series under this prefix, in catalogue order."""
        for spec in CATALOGUE:
            if spec.path[: len(self._prefix)] == self._prefix:
                yield spec.name


class _ApproachView(SeriesView):
    """The series ``prefix.<name>.<way>`` by attribute ``<name>``."""

    def __init__(self, store: SeriesStore, prefix: tuple[str, ...], way: str) -> None:
        super().__init__(store, prefix)
        self._way = way

    def __getattr__(self, name: str) -> Any:
        """Return the series ``prefix.name.way``."""
        key = ".".join((*self._prefix, name, self._way))
        if key in BY_NAME:
            return self._store.masked(key)
        raise AttributeError(f"No series {key!r} in the catalogue")


@dataclass(frozen=True)
class AnalysisResult:
    """Everything one analysis computes, on one time grid.

    Attributes
    ----------
    time : ndarray, shape (N,)
        Sample times (T).
    series : SeriesStore
        Every series of :data:`unsteady_frames.core.catalogue.CATALOGUE` and its validity.
    consistency : ConsistencyReport
    warnings : list of str
        About the fitted inputs, one message each: a fit that explains
        too little of its data, a degree too low for the derivatives a body
        feeds, a derivative whose 1-sigma band is wide
        (:func:`unsteady_frames.core.analysis.fit_warnings`); empty when both bodies are
        expressions.  The checks' own caveats are in ``consistency.warnings``.
    """

    time: FloatArray
    series: SeriesStore
    consistency: ConsistencyReport
    warnings: list[str] = field(default_factory=list)

    @property
    def mothership(self) -> SeriesView:
        """Return R(t)'s series (GS components), by attribute."""
        return SeriesView(self.series, ("mothership",))

    @property
    def mav_relative(self) -> SeriesView:
        """Return rbar(t)'s series as a curve (Frenet components), by attribute."""
        return SeriesView(self.series, ("mav_relative",))

    @property
    def mav(self) -> SeriesView:
        """Return the MAV's GS kinematics (r, v, a both ways), by attribute."""
        return SeriesView(self.series, ("mav",))

    @property
    def frame_motion(self) -> SeriesView:
        """Return the frame's motion (G, omega, alpha, Euler angles), by attribute."""
        return SeriesView(self.series, ("frame_motion",))
