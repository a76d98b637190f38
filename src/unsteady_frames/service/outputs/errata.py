"""The JSON of ``POST /v1/errata``: the report's series, the corrected ones, the table.

Like :mod:`unsteady_frames.service.outputs.to_json`, straight from numpy to orjson; an undefined
sample is ``null`` (a vector as a whole), and a non-finite value in a
defined sample answers 422 ``non-finite-result``.  :mod:`unsteady_frames.service.schemas.errata`
documents the layout.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any

import numpy as np
import orjson

from unsteady_frames.core import degeneracy
from unsteady_frames.core.published import AblationRow, Discrepancy, ErrataResult
from unsteady_frames.core.published.measures import PublishedMotion, QuantityDiscrepancies
from unsteady_frames.core.trajectory import FloatArray
from unsteady_frames.service.compute.errata import ErrataRun
from unsteady_frames.service.errors.catalogue import NON_FINITE_RESULT
from unsteady_frames.service.errors.problem import ApiProblem, FieldError
from unsteady_frames.service.outputs.to_json import analysis_document

METRIC = (
    "max_n |x_n - y_n| / max_n |truth_n| over the samples where the variant and the truth "
    "are both defined (Euclidean norms per sample); truth: the corrected direct derivative "
    "at the variant's times"
)
"""What every ``max_rel`` of the table measures."""


def _series(name: str, values: FloatArray, valid: np.ndarray, time: FloatArray) -> Any:
    """``values`` (N, ...) as JSON: an array, with null at the samples not ``valid``."""
    data = np.ascontiguousarray(values, dtype=np.float64)
    finite = np.isfinite(data.reshape(data.shape[0], -1)).all(axis=1)
    bad = valid & ~finite
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        message = (
            f"Not finite at t={time[first]:.17g} (sample {first}, {int(bad.sum())} samples in "
            "all): the trajectories overflow there."
        )
        raise ApiProblem(NON_FINITE_RESULT, f"{name}: {message}", [FieldError(name, message)])
    if valid.all():
        return data
    out: list[Any] = data.tolist()
    for index in np.flatnonzero(~valid).tolist():
        out[index] = None
    return out


def _masked(name: str, values: np.ma.MaskedArray, time: FloatArray) -> Any:
    return _series(name, np.ma.getdata(values), ~np.ma.getmaskarray(values), time)


def _two_way(
    name: str, transport: PublishedMotion, direct: PublishedMotion, time: FloatArray
) -> dict[str, Any]:
    out = {}
    for field in ("speed", "tangential_acceleration", "normal_acceleration"):
        out[field] = {
            "transport": _masked(f"{name}.{field}.transport", getattr(transport, field), time),
            "direct": _masked(f"{name}.{field}.direct", getattr(direct, field), time),
        }
    return out


def published_document(run: ErrataRun) -> dict[str, Any]:
    """Build the ``published`` group: the report's series, its errors reproduced on purpose."""
    errata = run.errata
    k, valid, t = errata.published, errata.published_defined, errata.published_time

    def series(path: str, values: FloatArray) -> Any:
        return _series(f"published.{path}", values, valid, t)

    runs = degeneracy.runs(~valid, "published_undefined", "mav")
    return {
        "time": np.ascontiguousarray(t),
        "first_sample_moved": bool(t[0] != errata.time[0]),
        "errors": [e.name for e in errata.errors],
        "data_reading": run.data_reading,
        "position": series("position", k.position),
        "relative_position": series("relative_position", k.relative_position),
        "euler_angles": {
            "phi": series("euler_angles.phi", k.euler_phi),
            "theta": series("euler_angles.theta", k.euler_theta),
            "psi": series("euler_angles.psi", k.euler_psi),
        },
        "euler_rates": {
            "phi": series("euler_rates.phi", k.euler_phi_rate),
            "theta": series("euler_rates.theta", k.euler_theta_rate),
            "psi": series("euler_rates.psi", k.euler_psi_rate),
        },
        "body_rates": series("body_rates", k.body_rates),
        "angular_velocity": series("angular_velocity", k.angular_velocity),
        "angular_acceleration": series("angular_acceleration", k.angular_acceleration),
        "velocity": {
            "transport": series("velocity.transport", k.velocity_transport),
            "direct": series("velocity.direct", k.velocity_direct),
        },
        "acceleration": {
            "transport": series("acceleration.transport", k.acceleration_transport),
            "direct": series("acceleration.direct", k.acceleration_direct),
        },
        **_two_way("published", errata.published_transport, errata.published_direct, t),
        "undefined": [
            {"start": float(t[r.first]), "stop": float(t[r.last]), "samples": r.last - r.first + 1}
            for r in runs
        ],
    }


def _number(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None


def _discrepancy(d: Discrepancy) -> dict[str, Any]:
    return {
        "max_rel": _number(d.max_rel),
        "max_abs": _number(d.max_abs),
        "at_time": d.at_time,
        "at_index": d.at_index,
    }


def _quantity(q: QuantityDiscrepancies) -> dict[str, Any]:
    return {
        "approaches": _discrepancy(q.approaches),
        "transport_vs_truth": _discrepancy(q.transport_vs_truth),
        "direct_vs_truth": _discrepancy(q.direct_vs_truth),
    }


def _row(row: AblationRow) -> dict[str, Any]:
    return {
        "label": row.label,
        "kind": row.kind,
        "error": row.error,
        "errors_in": list(row.errors_in),
        "first_sample_moved": row.first_sample_moved,
        "samples": row.samples,
        "velocity": _quantity(row.velocity),
        "acceleration": _quantity(row.acceleration),
    }


def ablation_document(errata: ErrataResult) -> dict[str, Any]:
    """Build the ``ablation`` group: the errors in play and one row per variant."""
    return {
        "metric": METRIC,
        "errors": [
            {
                "name": e.name,
                "number": e.number,
                "title": e.title,
                "published": e.published,
                "corrected": e.corrected,
                "why": e.why,
            }
            for e in errata.errors
        ],
        "rows": [_row(row) for row in errata.rows],
    }


def errata_document(run: ErrataRun, include: Collection[str] | None = None) -> dict[str, Any]:
    """Build the whole answer; ``include`` picks the groups of ``corrected``, as in /v1/analyses."""
    return {
        "time": np.ascontiguousarray(run.errata.time),
        "published": published_document(run),
        "corrected": analysis_document(run.corrected, include, run.corrected.fits),
        "ablation": ablation_document(run.errata),
    }


def errata_json(run: ErrataRun, include: Collection[str] | None = None) -> bytes:
    """Encode the response body, ``application/json``."""
    return orjson.dumps(errata_document(run, include), option=orjson.OPT_SERIALIZE_NUMPY)
