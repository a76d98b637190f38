"""The result object of one analysis: every series and the consistency report.

Conventions
-----------
- Series are declared in :mod:`unsteady_frames.core.catalogue` and named by their JSON path
  (``mav.velocity.direct``).  A :class:`~unsteady_frames.core.series_store.SeriesStore`
  holds one plain float64 array per series, shape ``(N, *spec.shape)``, and one
  boolean validity mask per mask group (:data:`unsteady_frames.core.catalogue.MASKS`).
- Where a series is undefined its data is 0 (never NaN or inf) and its
  mask is False; JSON writes null there, CSV an empty cell.
- Units: lengths and times are the user's (L, T); the catalogue gives each
  series' unit.
- ``result.mav.velocity.direct`` (attribute access by path) gives a
  ``numpy.ma.MaskedArray`` view for callers that want one; the hot path uses
  the store's ``data`` and ``valid_rows``.  The consistency report's types are
  in :mod:`unsteady_frames.core.consistency_report`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from unsteady_frames.core.catalogue import BY_NAME, CATALOGUE, GROUPS
from unsteady_frames.core.consistency_report import ConsistencyReport
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.trajectory import FloatArray

Masked = np.ma.MaskedArray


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


class _Group:
    """A top-level group of the catalogue, read as an attribute of a result: a SeriesView."""

    def __init__(self, doc: str) -> None:
        self.__doc__ = doc
        self._name = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self._name = name

    def __get__(self, result: AnalysisResult, owner: type | None = None) -> SeriesView:
        """Return the series of ``result`` under this group's name, by attribute."""
        return SeriesView(result.series, (self._name,))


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

    mothership = _Group("R(t)'s series (GS components).")
    mav_relative = _Group("rbar(t)'s series as a curve (Frenet components).")
    mav = _Group("The MAV's GS kinematics (r, v, a both ways).")
    frame_motion = _Group("The frame's motion (G, omega, alpha, Euler angles).")
