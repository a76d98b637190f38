"""The analysis of one chunk of the grid, as named steps (math.md sections 1 to 7, 11).

:func:`run_chunk` is the whole pipeline:

1. evaluate   -- the trajectories' derivative stacks (:mod:`.inputs`, section 1);
2. classify   -- the Frenet state of each curve, where it is defined (2, 7);
3. frame      -- the moving frame Q, omega, alpha (2, 4, 10): a
   :data:`unsteady_frames.core.moving_frame.FrameKind`, Frenet by default;
4. transport  -- r, v, a from the transport theorem (4);
5. direct     -- r, v, a by differentiating r = R + Q rbar (5);
6. Euler      -- 3-1-3 angles, rates and body rates of G (6);
7. checks     -- the consistency report's statistics (:mod:`.checks`,
   :mod:`.stencil_checks`, section 11) and the flagged runs (:mod:`.flagged_runs`).

The Frenet frame runs :mod:`.frenet_chunk`: every per-sample step is one of
:mod:`unsteady_frames.core.kinematics.steps`, the compiled kernel or its numpy
reference as the backend says, writing straight into the store.  Every other
frame kind runs :mod:`.any_frame` on numpy.  :mod:`.outputs` holds what a chunk
returns.  The transport and direct steps share their inputs (the derivative
stacks and the frame) and nothing else.
"""

from __future__ import annotations

from unsteady_frames.core.frames.outputs import FrenetStep
from unsteady_frames.core.moving_frame import FrameKind, frenet
from unsteady_frames.core.pipeline import any_frame, frenet_chunk
from unsteady_frames.core.pipeline.inputs import MAV_RELATIVE_ORDER, MOTHERSHIP_ORDER
from unsteady_frames.core.pipeline.outputs import ChunkOutput
from unsteady_frames.core.series_store import SeriesStore
from unsteady_frames.core.trajectory import FloatArray, Trajectory

__all__ = ["MAV_RELATIVE_ORDER", "MOTHERSHIP_ORDER", "ChunkOutput", "run_chunk"]


def run_chunk(
    mothership: Trajectory,
    mav_relative: Trajectory,
    t: FloatArray,
    dt: FloatArray,
    store: SeriesStore,
    *,
    offset: int = 0,
    with_checks: bool = True,
    frame_kind: FrameKind = frenet,
) -> ChunkOutput:
    """Run every step on the times ``t`` (shape (N,)) and write the series into ``store``.

    Parameters
    ----------
    mothership, mav_relative : Trajectory
        R(t) (GS components) and rbar(t) (frame components).
    t, dt : ndarray, shape (N,)
        The chunk's times and the whole grid's local steps there (T).
    store : SeriesStore
        The grid's series; this chunk is written at ``offset``.
    with_checks : bool
        False leaves out the stencil checks and the identities (they evaluate
        the trajectories at other times): for callers that want the series only.
    frame_kind : FrameKind
        The moving frame (:data:`unsteady_frames.core.moving_frame.FRAME_KINDS`): Frenet
        (:func:`unsteady_frames.core.moving_frame.frenet` or the analysis's
        :class:`unsteady_frames.core.frames.outputs.FrenetStep`) runs :mod:`.frenet_chunk`,
        every other kind :mod:`.any_frame`.
    """
    trajectories = (mothership, mav_relative)
    if frame_kind is frenet or type(frame_kind) is FrenetStep:
        return frenet_chunk.run_chunk(trajectories, t, dt, store, offset, with_checks)
    return any_frame.run_chunk(frame_kind, trajectories, t, dt, store, offset, with_checks)
