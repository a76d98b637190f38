"""The flight-path frame: along track, horizontal left, and up in the vertical plane of the track.

With T = R'/|R'| and a unit up vector k (the GS z axis unless given)::

    e1 = T,   e2 = (k x T) / |k x T|,   e3 = e1 x e2

e2 is horizontal (normal to k) and to the left of the track, e3 lies in the
vertical plane of the track (e3 = k on level flight).  The frame is defined
wherever the speed is nonzero and the track is not vertical; its angular
velocity has, along e1, e2, e3 (s = |R'|, |k x R'| = s |k x T|)::

    w1 = ((k x R'') . e3) / |k x R'|,   w2 = -(R'' . e3) / s,   w3 = (R'' . e2) / s

from e1' = w3 e2 - w2 e3 and e2' = w1 e3 - w3 e1 (e_i' = omega x e_i), and its
angular acceleration alpha = sum_i w_i' e_i (the sum of w_i e_i' is
omega x omega = 0), with::

    w1' = ((k x R''') . e3 + w2 (k x R'') . e1 - 2 w1 (k x R'') . e2) / |k x R'|
    w2' = (-R''' . e3 - 2 w2 (R'' . e1) + w1 (R'' . e2)) / s
    w3' = ( R''' . e2 - 2 w3 (R'' . e1) + w1 (R'' . e3)) / s

Everything is formed from the unit-scaled R^(k) / m_k (m_k the largest
|component|), so nothing is squared outside the float range.  The direct
approach does not use these formulas: :func:`flight_path_derivatives`
differentiates e1, e2, e3 with jets.
"""

from __future__ import annotations

import numpy as np

from unsteady_frames.core import jets, thresholds, vec
from unsteady_frames.core.errors import FrameError
from unsteady_frames.core.frames.solution import FrameSolution, disjoint_reasons
from unsteady_frames.core.thresholds import BoolArray
from unsteady_frames.core.trajectory import FloatArray

GS_UP = np.array([0.0, 0.0, 1.0])
"""The default up vector k: the GS z axis."""

VERTICAL_SINE_TOL = thresholds.VERTICAL_SINE_TOL
"""The track is vertical where |k x T| (the sine of its angle to k) is at most this (1 mrad)."""

# R', R'', R''' of a regular sample (the unit helix at t = 0: level track, not vertical):
# undefined samples are computed from it and masked, so no NaN or inf is ever formed.
_BENIGN = np.array([[0.0, 1.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def unit_up(up: FloatArray | None, *, field: str = "frame.up") -> FloatArray:
    """Return the up vector as a unit 3-vector, shape (3,); GS z when ``up`` is None.

    Raises
    ------
    FrameError
        ``up`` is not three finite numbers, or is zero.
    """
    if up is None:
        return GS_UP.copy()
    k = np.asarray(up, dtype=np.float64)
    if k.shape != (3,) or not np.isfinite(k).all():
        raise FrameError(f"Expected `up` to be three finite numbers; got {up!r}.", field=field)
    scaled, _ = vec.scaled(k)
    norm = float(np.sqrt(scaled @ scaled))
    if not norm > 0.0:
        raise FrameError("Expected a nonzero `up` vector; got [0, 0, 0].", field=field)
    return np.asarray(scaled / norm)


def flight_path_orientation(velocity: FloatArray, up: FloatArray | None = None) -> FloatArray:
    """Q = [e1 e2 e3] from R' alone, shape (N, 3, 3), GS components.

    Parameters
    ----------
    velocity : ndarray, shape (N, 3)
        R', GS components (finite).
    up : ndarray, shape (3,), optional
        Unit up vector (:func:`unit_up`); GS z when left out.

    Notes
    -----
    Entries are finite everywhere; they mean nothing where the speed is zero
    or the track vertical (see :func:`flight_path_frame`).
    """
    k = GS_UP if up is None else up
    tangent = vec.unit(vec.scaled(velocity)[0])
    e2 = vec.unit(vec.cross(np.broadcast_to(k, tangent.shape), tangent))
    return vec.right_handed(tangent, e2)


def flight_path_frame(
    mothership: FloatArray,
    dt: FloatArray,
    *,
    up: FloatArray | None = None,
    finite: BoolArray | None = None,
    moving: BoolArray | None = None,
) -> FrameSolution:
    """Compute the flight-path frame, its omega and alpha in closed form, and its validity.

    Parameters
    ----------
    mothership : ndarray, shape (K + 1, N, 3), K >= 3
        R, R', R'', R''' (more are ignored), GS components, length and time units
        of the caller.
    dt : ndarray, shape (N,)
        Local grid step (:func:`unsteady_frames.core.thresholds.local_step`), for the zero-speed
        test.
    up : ndarray, shape (3,), optional
        Unit up vector (:func:`unit_up`); GS z when left out.
    finite : ndarray of bool, shape (N,), optional
        Where the derivatives are finite (the others must be finite stand-ins).
    moving : ndarray of bool, shape (N,), optional
        Where the speed is nonzero, when the caller has decided it (as the
        analysis does for the mothership's curve); else decided here.

    Returns
    -------
    FrameSolution
        Reasons ``not_finite``, ``zero_speed`` (the speed vanishes against its
        change over one step, as for Frenet) and ``vertical_track``
        (|k x T| <= ``VERTICAL_SINE_TOL``).
    """
    k = GS_UP if up is None else up
    d1, d2, d3 = mothership[1], mothership[2], mothership[3]
    ok = np.ones(d1.shape[0], dtype=bool) if finite is None else finite
    a, m1 = vec.scaled(d1)
    a_norm = vec.norm(a)
    change = thresholds.change_over_step([vec.norm(d2)], dt)
    if moving is None:
        stopped = ok & thresholds.zero_speed(m1 * a_norm, change, m1)
    else:
        stopped = ok & ~moving
    moving = ok & ~stopped
    ks = np.broadcast_to(k, d1.shape)
    sine = vec.norm(vec.cross(ks, a)) / np.where(a_norm > 0.0, a_norm, 1.0)
    vertical = moving & (sine <= VERTICAL_SINE_TOL)
    valid = moving & ~vertical

    b, m2 = vec.scaled(d2)
    c, m3 = vec.scaled(d3)
    if not valid.all():
        undefined = ~valid
        a, b, c = a.copy(), b.copy(), c.copy()
        a[undefined], b[undefined], c[undefined] = _BENIGN
        m1, m2, m3 = (np.where(undefined, 1.0, m) for m in (m1, m2, m3))
        a_norm = vec.norm(a)
    e1 = a / a_norm[:, None]
    w = vec.cross(ks, e1)
    h = vec.norm(w)
    e2 = w / h[:, None]
    e3 = vec.cross(e1, e2)

    # rate = |R''|-scale / s and accel = |R'''|-scale / s: R''/s = rate b, R'''/s = accel c.
    rate = (m2 / m1) / a_norm
    accel = (m3 / m1) / a_norm
    kb, kc = vec.cross(ks, b), vec.cross(ks, c)
    b1, b2, b3 = vec.dot(b, e1), vec.dot(b, e2), vec.dot(b, e3)
    kb1, kb2, kb3 = vec.dot(kb, e1), vec.dot(kb, e2), vec.dot(kb, e3)
    w1 = rate * kb3 / h
    w2 = -rate * b3
    w3 = rate * b2
    w1_rate = (accel * vec.dot(kc, e3) + rate * w2 * kb1 - 2.0 * rate * w1 * kb2) / h
    w2_rate = -accel * vec.dot(c, e3) - 2.0 * rate * b1 * w2 + rate * b2 * w1
    w3_rate = accel * vec.dot(c, e2) - 2.0 * rate * b1 * w3 + rate * b3 * w1

    omega = w1[:, None] * e1 + w2[:, None] * e2 + w3[:, None] * e3
    alpha = w1_rate[:, None] * e1 + w2_rate[:, None] * e2 + w3_rate[:, None] * e3
    return FrameSolution(
        frame_q=np.stack([e1, e2, e3], axis=-1),
        omega_gs=omega,
        alpha_gs=alpha,
        valid=valid,
        reasons=disjoint_reasons(
            ("not_finite", ~ok), ("zero_speed", stopped), ("vertical_track", vertical)
        ),
    )


def level_stand_in(mothership: FloatArray, valid: BoolArray, up: FloatArray) -> FloatArray:
    """Replace R's derivatives where the frame is undefined by a level track normal to ``up``.

    ``mothership`` (K + 1, N, 3), GS components, is returned unchanged when
    ``valid`` (N,) holds everywhere, else copied with R = 0, R' a unit vector
    normal to the unit ``up`` (3,), R'' = up x R' and the higher derivatives 0
    at the undefined samples, so :func:`flight_path_derivatives` forms no NaN.
    """
    if valid.all():
        return mothership
    out = mothership.copy()
    side = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    along = vec.cross(up[None], side[None])[0]
    along /= np.sqrt(along @ along)
    out[:, ~valid] = 0.0
    out[1, ~valid] = along
    out[2, ~valid] = vec.cross(up[None], along[None])[0]
    return out


def flight_path_derivatives(
    mothership: FloatArray, order: int, *, up: FloatArray | None = None
) -> FloatArray:
    """Q = [e1 e2 e3] and its time derivatives by jet arithmetic (no omega, no alpha).

    Parameters
    ----------
    mothership : ndarray, shape (K + 1, N, 3), K >= order + 1
        R, R', ..., GS components, at samples where the frame is defined
        (others must hold regular stand-ins).
    order : int
        Highest derivative of Q wanted.
    up : ndarray, shape (3,), optional
        Unit up vector; GS z when left out.

    Returns
    -------
    ndarray, shape (order + 1, N, 3, 3)
        ``out[j]`` is d^j Q / dt^j, columns e1, e2, e3, GS components.
    """
    k = GS_UP if up is None else up
    velocity = jets.unit_scaled(jets.from_derivatives(mothership[1 : order + 2]))[0]
    up_jet = np.zeros_like(velocity)
    up_jet[0] = k
    e1 = jets.normalize_scaled(velocity)
    e2 = jets.normalize(jets.cross(up_jet, velocity))
    e3 = jets.cross(e1, e2)
    return jets.to_derivatives(np.stack([e1, e2, e3], axis=-1))
