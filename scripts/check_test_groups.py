"""Check that the test runs of .ci/run together select every test exactly once.

.ci/run runs the default selection (the unit layer, pyproject.toml's addopts)
and ``-m GROUP`` once for each marker registered in pyproject.toml.  This
collects each of those selections, and every test (``-m ""``), with
``pytest --collect-only -q``, prints how many tests each run selects, and
fails naming the tests that no run selects or that several runs select.

    python scripts/check_test_groups.py            # the check (.ci/run runs it)
    python scripts/check_test_groups.py --groups   # the group markers, one a line
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def groups() -> list[str]:
    """Return the markers registered in pyproject.toml: each is one run of .ci/run."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    markers: list[str] = config["tool"]["pytest"]["ini_options"]["markers"]
    return [marker.split(":", 1)[0].strip() for marker in markers]


def collected(*selection: str) -> set[str]:
    """Return the node ids of the tests that ``pytest *selection`` would run."""
    command = [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider"]
    done = subprocess.run(
        [*command, "-n", "0", *selection], cwd=ROOT, capture_output=True, text=True, check=False
    )
    if done.returncode not in (0, 5):  # 5: the selection is empty
        raise SystemExit(f"{' '.join(command)} {' '.join(selection)}:\n{done.stdout}{done.stderr}")
    return {line for line in done.stdout.splitlines() if "::" in line}


def main() -> int:
    """Print each run's count; return 1 if a test is in no run or in several."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--groups", action="store_true", help="print the group markers and stop")
    if parser.parse_args().groups:
        print("\n".join(groups()))
        return 0
    every = collected("-m", "")
    runs = {"the unit layer (default)": collected()}
    runs |= {f"-m {group}": collected("-m", group) for group in groups()}
    for name, tests in runs.items():
        print(f"{name}: {len(tests)} tests")
    counts = Counter(test for tests in runs.values() for test in tests)
    missed = sorted(every - counts.keys())
    repeated = sorted(test for test, count in counts.items() if count > 1)
    for test in missed:
        print(f"in no run: {test}")
    for test in repeated:
        print(f"in {counts[test]} runs: {test}")
    print(f"{len(every)} tests: {len(missed)} in no run, {len(repeated)} in more than one")
    return 1 if missed or repeated else 0


if __name__ == "__main__":
    sys.exit(main())
