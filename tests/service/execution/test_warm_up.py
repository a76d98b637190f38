"""After the start-up warm-up, the report example compiles nothing at request time."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

from unsteady_frames.core.kernels import backend

PROGRAM = textwrap.dedent(
    """
    import sys

    from numba.core.registry import CPUDispatcher

    from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE
    from unsteady_frames.service.schemas.requests import AnalysisRequest
    from unsteady_frames.service.compute.analysis import run_analysis
    from unsteady_frames.service.ops.settings import Settings
    from unsteady_frames.service.execution.warmup import analyse_report_example

    def compiled():
        found = {}
        for name, module in list(sys.modules.items()):
            if not name.startswith("unsteady_frames."):
                continue
            for attribute, value in list(vars(module).items()):
                if isinstance(value, CPUDispatcher):
                    found[f"{name}.{attribute}"] = len(value.signatures)
        return found

    settings = Settings()
    assert analyse_report_example(settings).startswith("numba, ")
    before = compiled()
    run_analysis(AnalysisRequest.model_validate(REPORT_EXAMPLE), settings)
    after = compiled()
    grown = sorted(k for k in after if after[k] != before.get(k, 0))
    print(len(before), "dispatchers")
    print("compiled by the request:", grown)
    sys.exit(1 if grown else 0)
    """
)


@pytest.mark.skipif(backend() != "numba", reason="the numba kernels are not in use")
def test_the_report_example_compiles_nothing_after_the_warm_up() -> None:
    # A fresh process, as a worker is: what the warm-up compiled or loaded is all
    # the report example's request needs (every kernel it calls, every signature).
    done = subprocess.run(
        [sys.executable, "-c", PROGRAM], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert int(done.stdout.split()[0]) >= 10  # the kernels were found at all


COUNT = textwrap.dedent(
    """
    import numpy as np

    from unsteady_frames.core.kinematics.rounding_kernel import frenet_rate_bounds_kernel
    from unsteady_frames.core.warm import compiled_in_this_process

    d = np.ones((5, 2, 3))
    frenet_rate_bounds_kernel(d, False, np.empty(2), np.empty(2))
    print(compiled_in_this_process())
    """
)


@pytest.mark.slow
@pytest.mark.skipif(backend() != "numba", reason="the numba kernels are not in use")
def test_the_compile_count_tells_a_cold_cache_from_a_warm_one(tmp_path) -> None:
    # What the container check reads in the server's log ("kernels: numba, 0 compiled").
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    counts = [
        subprocess.run(
            [sys.executable, "-c", COUNT], capture_output=True, text=True, timeout=120, env=env
        )
        for _ in range(2)
    ]
    assert [done.returncode for done in counts] == [0, 0], [done.stderr for done in counts]
    cold, warm = (int(done.stdout.split()[-1]) for done in counts)
    assert cold >= 1  # the kernel, and the vec3 helpers it calls
    assert warm == 0
