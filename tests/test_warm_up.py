"""After the start-up warm-up, the report example compiles nothing at request time."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from core.kernels import backend

PROGRAM = textwrap.dedent(
    """
    import sys

    from numba.core.registry import CPUDispatcher

    from service.schemas import REPORT_EXAMPLE, AnalysisRequest
    from service.runner import run_analysis
    from service.settings import Settings
    from service.warmup import analyse_report_example

    def compiled():
        found = {}
        for name, module in list(sys.modules.items()):
            if not name.startswith(("core", "service")):
                continue
            for attribute, value in list(vars(module).items()):
                if isinstance(value, CPUDispatcher):
                    found[f"{name}.{attribute}"] = len(value.signatures)
        return found

    settings = Settings()
    assert analyse_report_example(settings) == "numba"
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
