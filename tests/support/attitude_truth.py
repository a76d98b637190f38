"""A closed-form attitude for the smoothing tests: 3-2-1 angles, each a sinusoid.

yaw, pitch, roll = A sin(w t + phase); omega and alpha follow from the
angles' derivatives (body rates of the 3-2-1 sequence, then Q), with no
numerical differentiation.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

AMPLITUDE = np.array([0.8, 0.3, 0.5])
"""Of yaw, pitch, roll, rad."""
RATE = np.array([0.21, 0.37, 0.53])
"""Their angular frequencies, rad/s (|omega| about 0.25 rad/s median)."""
PHASE = np.array([0.3, 1.1, -0.4])


def truth(t: np.ndarray) -> tuple[Rotation, np.ndarray, np.ndarray]:
    """Return Q (body to GS), omega_gs (N, 3) and alpha_gs (N, 3) at times t (N,)."""
    arg = np.multiply.outer(t, RATE) + PHASE
    y, p, r = (AMPLITUDE * np.sin(arg)).T
    y1, p1, r1 = (AMPLITUDE * RATE * np.cos(arg)).T
    y2, p2, r2 = (-AMPLITUDE * RATE**2 * np.sin(arg)).T
    sp, cp, sr, cr = np.sin(p), np.cos(p), np.sin(r), np.cos(r)
    body = np.stack([r1 - y1 * sp, p1 * cr + y1 * cp * sr, -p1 * sr + y1 * cp * cr], -1)
    body_rate = np.stack(
        [
            r2 - y2 * sp - y1 * p1 * cp,
            p2 * cr - p1 * r1 * sr + y2 * cp * sr - y1 * p1 * sp * sr + y1 * cp * cr * r1,
            -p2 * sr - p1 * r1 * cr + y2 * cp * cr - y1 * p1 * sp * cr - y1 * cp * sr * r1,
        ],
        -1,
    )
    rotation = Rotation.from_euler("ZYX", np.stack([y, p, r], -1))
    # alpha_gs = (Q omega_body)' = Q omega_body' (the Q' term is Q (omega x omega) = 0)
    return rotation, rotation.apply(body), rotation.apply(body_rate)


def noisy_quaternions(t: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Return the truth's quaternions (N, 4) turned by white noise of sigma rad per body axis."""
    rotation = truth(t)[0] * Rotation.from_rotvec(rng.normal(0.0, sigma, (t.size, 3)))
    return np.asarray(rotation.as_quat())
