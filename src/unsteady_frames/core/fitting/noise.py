"""How noisy a sampled component is, and when it counts as exact."""

from __future__ import annotations

import math

import numpy as np

from unsteady_frames.core.trajectory import FloatArray

EXACT_RESIDUAL_RTOL = 1e-13
"""Residuals below this fraction of max |y| count as exact in the AICc (see fit_polynomial)."""

_NOISE_DIFFERENCE_ORDER = 4


def estimate_noise(y: FloatArray, order: int = _NOISE_DIFFERENCE_ORDER) -> float:
    """Estimate the standard deviation of white noise on smooth data, from differences.

    The m-th differences of independent noise of variance sigma^2 have
    variance C(2m, m) sigma^2, while those of a smooth signal sampled at
    step h shrink like h^m; so

        sigma^2 ~ mean((Delta^m y)^2) / C(2m, m),   m = 4 (70 = C(8, 4)).

    The signal's part makes this an overestimate when the sampling is coarse
    for the signal's wiggles.  m drops to N - 1 for fewer than 5 samples.

    Parameters
    ----------
    y : ndarray, shape (N,)
        Samples of one component, in time order, N >= 2.
    order : int
        The difference order m.

    Returns
    -------
    float
        sigma, in the unit of y.
    """
    m = max(1, min(order, y.shape[0] - 1))
    differences = np.diff(y, m)
    return math.sqrt(float(np.mean(differences**2)) / math.comb(2 * m, m))
