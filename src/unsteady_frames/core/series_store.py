"""The series store: every series of the catalogue on one grid, as plain arrays.

A :class:`SeriesStore` holds one float64 array per series of
:data:`unsteady_frames.core.catalogue.CATALOGUE`, shape ``(N, *spec.shape)``,
all views of one allocation, and one boolean validity mask per mask group
(:data:`unsteady_frames.core.catalogue.MASKS`), shape (N,).  It is allocated
once for the grid and written chunk by chunk; where a series is undefined its
data is 0 (never NaN or inf) and its mask False.  Units are the user's (L, T),
as the catalogue gives them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsteady_frames.core import kernels
from unsteady_frames.core.catalogue import BY_NAME, CATALOGUE, MaskName, mask_names
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray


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
