"""The call the errata routes make: a validated request in, the report's method beside ours out.

:func:`run_errata` first runs the corrected analysis exactly as
``POST /v1/analyses`` does (:func:`unsteady_frames.service.compute.analysis.run_analysis`: limits,
expressions, fits, time grid and every problem they raise), then the
report's formulas on the same trajectories (:func:`unsteady_frames.core.published.errata_analysis`).
It does no maths of its own.

Only here can a file be read "as published": the report's data code takes
rbar_B from column 1, the time (``bread = Pos_read(:,1)``).  With
``data_reading="published"`` and an uploaded ``mav_file``, the published
series use a fit of the file read that way, the truth the file read right,
and the table gains the data-code error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from unsteady_frames.core.expressions.grammar import ExpressionLimits
from unsteady_frames.core.expressions.trajectory import compile_trajectory
from unsteady_frames.core.published import ErrataResult, errata_analysis
from unsteady_frames.core.samples import Samples
from unsteady_frames.core.trajectory import Trajectory
from unsteady_frames.service.compute.analysis import RunResult, fit_bodies, run_analysis, time_grid
from unsteady_frames.service.errors.catalogue import INVALID_FRAME
from unsteady_frames.service.errors.problem import ApiProblem, FieldError, summarize
from unsteady_frames.service.ops.settings import Settings
from unsteady_frames.service.schemas.bodies import BodyInput, SamplesInput
from unsteady_frames.service.schemas.frames import frame_kind
from unsteady_frames.service.schemas.requests import AnalysisRequest

DataReading = Literal["published", "corrected"]
"""How an uploaded MAV file is read: the report's way (rbar_B = the time column) or right."""


@dataclass(frozen=True)
class ErrataRun:
    """The errata of one request.

    Attributes
    ----------
    errata : ErrataResult
        The published series, the corrected analysis and the ablation table.
    corrected : RunResult
        The corrected analysis with its fits (what ``POST /v1/analyses`` answers).
    data_reading : str or None
        ``published`` or ``corrected`` when a MAV file was uploaded, else None.
    """

    errata: ErrataResult
    corrected: RunResult
    data_reading: DataReading | None


def run_errata(
    request: AnalysisRequest, settings: Settings, data_reading: DataReading | None = None
) -> ErrataRun:
    """Run the report's method and the corrected one on ``request``.

    Parameters
    ----------
    request : AnalysisRequest
        Validated; for an upload, as :func:`unsteady_frames.service.inputs.uploads.parse_upload`
        made it.
    settings : Settings
    data_reading : {"published", "corrected"}, optional
        How an uploaded ``mav_file`` is read for the published series;
        ignored when the MAV is not an uploaded file.

    Raises
    ------
    ApiProblem
        Every problem of ``POST /v1/analyses`` (the corrected analysis runs first).
    """
    if frame_kind(request.frame) != "frenet":
        issue = FieldError(
            "frame",
            "The errata compare the report's method, which is the Frenet frame's; leave "
            '`frame` out (or "frenet")',
        )
        raise ApiProblem(INVALID_FRAME, summarize([issue]), [issue])
    corrected = run_analysis(request, settings)
    limits = ExpressionLimits(max_length=settings.max_expression_length)
    mothership = _trajectory(request, "mothership", corrected, limits)
    mav = _trajectory(request, "mav", corrected, limits)
    uploaded = request.mav.samples is not None and request.mav.samples.source is not None
    reading = data_reading if uploaded else None
    as_published = _read_as_published(request, settings) if reading == "published" else None
    errata = errata_analysis(
        mothership,
        mav,
        time_grid(request, corrected.fits),
        mav_as_published=as_published,
        corrected=corrected,
    )
    return ErrataRun(errata=errata, corrected=corrected, data_reading=reading)


def _trajectory(
    request: AnalysisRequest, name: str, corrected: RunResult, limits: ExpressionLimits
) -> Trajectory:
    """Return the body's trajectory as the corrected analysis used it (compiles are cached)."""
    if name in corrected.fits:
        return corrected.fits[name]
    body: BodyInput = getattr(request, name)
    assert body.position is not None
    return compile_trajectory(body.position, request.parameters, limits=limits)


def _read_as_published(request: AnalysisRequest, settings: Settings) -> Trajectory:
    """Read the MAV file as the report's code reads it, rbar_B := time, and fit it the same way.

    Reproduces the report's ``bread = Pos_read(:,1)`` on purpose.
    """
    samples_input = request.mav.samples
    assert samples_input is not None
    assert samples_input.source is not None
    samples = samples_input.to_samples(settings.max_data_rows)
    position = np.array(samples.position)
    position[:, 2] = samples.t
    misread = Samples(t=samples.t, position=position, header=samples.header)
    body = request.mav.model_copy(
        update={"samples": SamplesInput.from_file(misread, samples_input.source)}
    )
    fits = fit_bodies(request.model_copy(update={"mav": body}), settings)
    return fits["mav"]
