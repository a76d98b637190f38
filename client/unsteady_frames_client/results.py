"""An analysis answer with every series as a numpy array, named as in the JSON.

Undefined samples (JSON ``null``: the frame or an angle is undefined there)
are **masked**: every series is a :class:`numpy.ma.MaskedArray` whose mask is
set at the null samples, and whose data there is NaN, so that dropping the
mask (``np.asarray``) gives NaN, never a number that looks valid.  A null
vector or matrix masks the whole row.  ``to_pandas()`` writes them as NaN,
pandas' missing value.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import pandas

NOT_SERIES = frozenset({"time", "consistency", "fit"})
"""Top-level groups that are not per-sample series."""

GS = ("x", "y", "z")
FRENET = ("T", "N", "B")
ROTATION = tuple(f"{row}.{col}" for row in FRENET for col in GS)
FRENET_SERIES = frozenset({"frame_motion.angular_velocity_frenet", "frame_motion.euler_body_rates"})
"""Series outside ``mav_relative`` whose components are along T, N, B."""
SCALAR_PARTS = frozenset(
    {
        "speed",
        "tangential_acceleration",
        "normal_acceleration",
        "curvature",
        "torsion",
        "euler_angles",
        "euler_rates",
    }
)
"""Path parts that make a series scalar (used when every sample is null: no shape to copy)."""


def row_shape_of(name: str) -> tuple[int, ...]:
    """Return a series' per-sample shape by its name: () scalar, (3, 3) the rotation, else (3,)."""
    parts = set(name.split("."))
    if parts & SCALAR_PARTS:
        return ()
    return (3, 3) if name == "frame_motion.rotation" else (3,)


def component_labels(name: str, width: int) -> tuple[str, ...]:
    """Labels of a series' components, as in the service's CSV columns.

    GS x, y, z; T, N, B for ``mav_relative.*`` and the Frenet-component
    rates; ``T.x`` .. ``B.z`` for the rotation G (row T holds T's GS
    components); ``0``, ``1``, ... for anything else of an unusual width.
    """
    if width == 9 and name == "frame_motion.rotation":
        return ROTATION
    if width == 3:
        return FRENET if name.startswith("mav_relative.") or name in FRENET_SERIES else GS
    return tuple(str(index) for index in range(width))


def series_array(values: list[Any], name: str = "") -> np.ma.MaskedArray:
    """Read a JSON list of numbers, vectors or matrices (any may be null) as a masked float array.

    Shape (N,), (N, 3) or (N, 3, 3): the shape of the first non-null entry,
    or, when every entry is null, the shape the series ``name`` has.
    """
    count = len(values)
    template = next((value for value in values if value is not None), None)
    if template is None:
        shape = (count, *row_shape_of(name))
        return np.ma.MaskedArray(np.full(shape, np.nan), mask=np.ones(shape, dtype=bool))
    row_shape = np.shape(template)
    if all(value is not None for value in values):
        data = np.asarray(values, dtype=np.float64)
        return np.ma.MaskedArray(data, mask=np.zeros(data.shape, dtype=bool))
    filler = np.full(row_shape, np.nan).tolist() if row_shape else np.nan
    data = np.asarray([filler if value is None else value for value in values], dtype=np.float64)
    rows = np.fromiter((value is None for value in values), dtype=bool, count=count)
    mask = np.broadcast_to(rows.reshape((count,) + (1,) * len(row_shape)), data.shape).copy()
    return np.ma.MaskedArray(data, mask=mask)


class SeriesGroup(Mapping[str, Any]):
    """One group or subgroup of series: ``analysis.mav.velocity`` with ``.direct``, ``.transport``.

    Attribute access and ``group["direct"]`` give a masked array for a series,
    a :class:`SeriesGroup` for a subgroup, and the plain JSON value for
    anything else.
    """

    def __init__(self, path: str, node: Mapping[str, Any], series: Mapping[str, Any]) -> None:
        self._path = path
        self._node = node
        self._series = series

    def __getitem__(self, key: str) -> Any:
        """Return the series (masked array), subgroup or plain value ``key`` of this group."""
        value = self._node[key]
        name = f"{self._path}.{key}"
        if name in self._series:
            return self._series[name]
        if isinstance(value, Mapping):
            return SeriesGroup(name, value, self._series)
        return value

    def __getattr__(self, key: str) -> Any:
        """Return ``self[key]``, as an attribute."""
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            return self[key]
        except KeyError:
            known = list(self._node)
            raise AttributeError(f"{self._path!r} has no {key!r}; it has {known}") from None

    def __iter__(self) -> Iterator[str]:
        """Iterate over the names in this group."""
        return iter(self._node)

    def __len__(self) -> int:
        """Return the number of names in this group."""
        return len(self._node)

    def __repr__(self) -> str:
        """Show the group's path and names."""
        return f"SeriesGroup({self._path!r}, keys={list(self._node)})"


def _walk(path: str, node: Any, count: int, out: dict[str, np.ma.MaskedArray]) -> None:
    if isinstance(node, Mapping):
        for key, value in node.items():
            _walk(f"{path}.{key}", value, count, out)
    elif isinstance(node, list) and len(node) == count:
        out[path] = series_array(node, path)


class Analysis:
    """The answer of ``POST /v1/analyses``.

    Attributes
    ----------
    time : numpy.ndarray
        (N,) sample times.
    series : dict of str to numpy.ma.MaskedArray
        Every per-sample series by its JSON path: ``"mav.velocity.direct"``
        (N, 3), ``"mothership.curvature"`` (N,), ``"frame_motion.rotation"``
        (N, 3, 3).  Masked where the JSON has null (data NaN there).
    raw : dict
        The decoded JSON document, untouched.

    The same series are reachable by attribute, ``analysis.mav.velocity.direct``,
    or by name, ``analysis["mav.velocity.direct"]``.  A group left out by
    ``include`` is absent (AttributeError / KeyError).
    """

    def __init__(self, document: Mapping[str, Any]) -> None:
        self.raw: dict[str, Any] = dict(document)
        self.time = np.asarray(document["time"], dtype=np.float64)
        count = self.time.shape[0]
        series: dict[str, np.ma.MaskedArray] = {}
        for group, node in document.items():
            if group not in NOT_SERIES:
                _walk(group, node, count, series)
        self.series = series

    def __getitem__(self, name: str) -> np.ma.MaskedArray:
        """Return the series at the JSON path ``name`` (dots), a masked array."""
        return self.series[name]

    def __getattr__(self, group: str) -> SeriesGroup:
        """Return the group ``group`` of the answer (``analysis.mav``, ...)."""
        if group.startswith("_") or group in NOT_SERIES or group not in self.raw:
            raise AttributeError(f"no group {group!r} in this analysis (see include)")
        node = self.raw[group]
        if not isinstance(node, Mapping):
            raise AttributeError(group)
        return SeriesGroup(group, node, self.series)

    def __repr__(self) -> str:
        """Show the number of samples and of series."""
        return f"Analysis(samples={self.time.shape[0]}, series={len(self.series)})"

    @property
    def consistency(self) -> dict[str, Any]:
        """The consistency report as JSON (``consistency["velocity"]["max_rel"]``, ...)."""
        report = self.raw.get("consistency")
        if report is None:
            raise AttributeError("no consistency report in this analysis (see include)")
        return dict(report)

    @property
    def consistent(self) -> bool:
        """``consistency.consistent``: every comparison passed."""
        return bool(self.consistency["consistent"])

    @property
    def warnings(self) -> list[str]:
        """``consistency.warnings`` (extrapolated fits, fits of too low a degree, ...)."""
        return list(self.consistency.get("warnings", []))

    @property
    def degenerate(self) -> list[dict[str, Any]]:
        """``consistency.degenerate``: the intervals where something is undefined."""
        return list(self.consistency.get("degenerate", []))

    @property
    def fit(self) -> dict[str, Any] | None:
        """The fit report of each body given as samples (``fit["mav"]["components"]``), or None."""
        fit = self.raw.get("fit")
        return None if fit is None else dict(fit)

    def columns(self) -> dict[str, np.ndarray]:
        """One (N,) float array per scalar column, named as the service's CSV columns.

        ``time``, then ``mav.velocity.direct.x`` and so on; NaN where undefined.
        """
        count = self.time.shape[0]
        table: dict[str, np.ndarray] = {"time": self.time}
        for name, values in self.series.items():
            flat = values.filled(np.nan).reshape(count, -1)
            labels = component_labels(name, flat.shape[1]) if values.ndim > 1 else ()
            if not labels:
                table[name] = flat[:, 0]
                continue
            for index, label in enumerate(labels):
                table[f"{name}.{label}"] = flat[:, index]
        return table

    def to_pandas(self, *, wide: bool = False) -> pandas.DataFrame:
        """Return the series as a pandas DataFrame (needs pandas), NaN where undefined.

        Tidy (default): one row per sample, series and component, columns
        ``time``, ``series`` (the JSON path), ``component`` (``x``, ``T``,
        ``T.x``; empty for a scalar) and ``value``.  ``wide=True``: one row per
        sample and one column per scalar, the CSV answer's columns.
        """
        try:
            import pandas as pd
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from exc
        columns = self.columns()
        if wide:
            return pd.DataFrame(columns)
        count = self.time.shape[0]
        names, components, values = [], [], []
        for name, array in self.series.items():
            flat = array.filled(np.nan).reshape(count, -1)
            labels = component_labels(name, flat.shape[1]) if array.ndim > 1 else ("",)
            names.append(np.repeat(np.array([name], dtype=object), count * len(labels)))
            components.append(np.tile(np.array(labels, dtype=object), count))
            values.append(flat.reshape(-1))
        repeats = [len(v) // count for v in values]
        times = [np.repeat(self.time, r) for r in repeats]
        if not values:
            return pd.DataFrame(columns=["time", "series", "component", "value"])
        return pd.DataFrame(
            {
                "time": np.concatenate(times),
                "series": np.concatenate(names),
                "component": np.concatenate(components),
                "value": np.concatenate(values),
            }
        )
