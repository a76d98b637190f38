"""A changed threshold reaches the compiled kernels, whatever numba's disk cache holds.

Numba's cache checks only a kernel's own source file: a threshold frozen into the
machine code at compile time would survive an edit of ``core/thresholds.py``.  The
kernels take the thresholds as arguments instead (:mod:`core.kinematics.steps`).
Each run is a fresh process on one temporary ``NUMBA_CACHE_DIR``: the first
compiles and caches every kernel with the shipped thresholds, the next ones change
a threshold (as an edit of the file would) and must see the kernel follow it,
from the cache, compiling nothing.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from unsteady_frames.core import kernels

pytestmark = [
    pytest.mark.skipif(not kernels.NUMBA_AVAILABLE, reason="numba is not installed"),
    pytest.mark.slow,
]

PROGRAM = textwrap.dedent(
    """
    import json
    import sys

    import numpy as np

    from unsteady_frames.core import thresholds

    name, value = sys.argv[1], sys.argv[2]
    if value != "shipped":
        setattr(thresholds, name, float(value))  # as an edit of core/thresholds.py would

    from unsteady_frames.core.kernels import backend
    from unsteady_frames.core.warm import compiled_in_this_process, warm_up
    from unsteady_frames.core.kinematics import steps
    from unsteady_frames.core.kinematics.arrays import (
        CurveArrays, DirectArrays, EulerArrays, PathInputs
    )

    warm_up()
    # X' along x, X'' 5 mrad off it; B 5 mrad off +k (theta = 5 mrad): both sines at 5e-3.
    d = np.zeros((5, 1, 3))
    d[1, 0] = [1.0, 0.0, 0.0]
    d[2, 0] = [1.0, 0.005 * np.cos(0.005), 0.005 * np.sin(0.005)]
    dt, finite = np.full(1, 1e-3), np.ones(1, dtype=bool)
    curve = CurveArrays.allocate(1)
    steps.curve(d, dt, finite, False, curve)
    direct = DirectArrays.allocate(1)
    steps.direct(PathInputs(d, d[:4], finite, finite, False), direct)

    euler = EulerArrays.allocate(1)
    steps.euler(direct.frame_q, direct.frame_q_rate, finite, euler)
    print(json.dumps({
        "backend": backend(),
        "curved": bool(curve.curved[0]),
        "euler_regular": bool(euler.regular[0]),
        "compiled": compiled_in_this_process(),
    }))
    """
)


def _run(cache: Path, name: str, value: str) -> dict[str, object]:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    env.pop(kernels.BACKEND_VARIABLE, None)
    done = subprocess.run(
        [sys.executable, "-c", PROGRAM, name, value],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=True,
    )
    found: dict[str, object] = json.loads(done.stdout.splitlines()[-1])
    assert found["backend"] == "numba"
    return found


@pytest.mark.parametrize(
    ("name", "verdict"), [("SINE_TOL", "curved"), ("EULER_SINE_TOL", "euler_regular")]
)
def test_a_changed_threshold_reaches_the_cached_kernel(
    tmp_path: Path, name: str, verdict: str
) -> None:
    shipped = _run(tmp_path, name, "shipped")
    assert shipped[verdict] is True  # 5e-3 is above the shipped 1e-3
    assert shipped["compiled"] > 0  # a cold cache: everything compiled, and written
    changed = _run(tmp_path, name, "1e-2")
    assert changed[verdict] is False  # 5e-3 is below the new threshold: the kernel saw it
    assert changed["compiled"] == 0  # from the cache: the thresholds are arguments
    again = _run(tmp_path, name, "1e-2")
    assert again == changed  # the second run after the change compiles nothing either
    back = _run(tmp_path, name, "shipped")
    assert back == {**shipped, "compiled": 0}
