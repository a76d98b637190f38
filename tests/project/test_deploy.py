"""deploy/: the Kubernetes manifests and the compose file are valid and agree with the service.

Schemas: kubernetes-validate (strict: an unknown field fails) and the compose
specification's schema as vendored by check-jsonschema; both offline.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import kubernetes_validate
import pytest
import yaml

from unsteady_frames.service.ops.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
KUBERNETES = sorted((ROOT / "deploy" / "kubernetes").glob("*.yaml"))
COMPOSE = ROOT / "deploy" / "compose.yaml"
KUBERNETES_VERSIONS = ("1.30.0", kubernetes_validate.latest_version())
"""The oldest Kubernetes release still commonly run, and the newest the validator knows."""

GOVERNANCE_SETTINGS = {
    "UNSTEADY_FRAMES_REQUEST_TIMEOUT_S",
    "UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB",
    "UNSTEADY_FRAMES_MAX_CONCURRENT",
    "UNSTEADY_FRAMES_QUEUE_SIZE",
    "UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S",
}
"""Names fixed with the governance work (issue 8), accepted before its Settings fields exist."""

MEMORY_BUDGET = "1Gi"
"""Per process: four concurrent requests at the sample limit peak under 1 GB (issue 8)."""


BASELINE_MB = 256
"""Memory of an idle server with its libraries loaded, rounded up (MiB)."""


def mebibytes(quantity: str) -> float:
    """``1Gi``, ``1536Mi`` (Kubernetes) or ``1g``, ``1536m`` (compose) in MiB."""
    number, unit = re.fullmatch(r"(\d+)([A-Za-z]*)", quantity).groups()  # type: ignore[union-attr]
    return int(number) * {"Gi": 1024, "Mi": 1, "g": 1024, "m": 1}[unit]


def manifests() -> dict[str, dict[str, Any]]:
    """Kind -> the one document of that kind under deploy/kubernetes/."""
    documents = [d for path in KUBERNETES for d in yaml.safe_load_all(path.read_text()) if d]
    kinds = {d["kind"]: d for d in documents}
    assert len(kinds) == len(documents), "one document per kind expected"
    return kinds


def api_container() -> dict[str, Any]:
    (container,) = manifests()["Deployment"]["spec"]["template"]["spec"]["containers"]
    return container


def kubernetes_env() -> dict[str, str]:
    return {item["name"]: item["value"] for item in api_container()["env"]}


def compose_service() -> dict[str, Any]:
    return yaml.safe_load(COMPOSE.read_text())["services"]["api"]


def seconds(duration: str) -> float:
    """Compose's ``15s`` / ``1m30s`` in seconds."""
    parts = re.fullmatch(r"(?:(\d+)m)?(?:(\d+)s)?", duration)
    assert parts, duration
    assert any(parts.groups()), duration
    return 60 * int(parts[1] or 0) + int(parts[2] or 0)


@pytest.mark.parametrize("version", KUBERNETES_VERSIONS)
@pytest.mark.parametrize("path", KUBERNETES, ids=lambda p: p.name)
def test_kubernetes_manifest_is_valid(path: Path, version: str) -> None:
    for document in yaml.safe_load_all(path.read_text()):
        kubernetes_validate.validate(document, version, strict=True)


def test_compose_file_is_valid() -> None:
    checker = Path(sys.executable).parent / "check-jsonschema"
    result = subprocess.run(
        [str(checker), "--builtin-schema", "vendor.compose-spec", str(COMPOSE)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_setting_is_one_the_service_reads() -> None:
    known = {f"UNSTEADY_FRAMES_{name.upper()}" for name in Settings.model_fields}
    env = kubernetes_env()
    assert set(env) <= known | GOVERNANCE_SETTINGS, set(env) - known - GOVERNANCE_SETTINGS
    assert GOVERNANCE_SETTINGS <= set(env)
    assert compose_service()["environment"] == env, "compose and Kubernetes settings differ"


def test_probes_and_ports_match_the_service() -> None:
    container = api_container()
    env = kubernetes_env()
    (port,) = container["ports"]
    assert port["containerPort"] == int(env["UNSTEADY_FRAMES_PORT"])
    assert env["UNSTEADY_FRAMES_HOST"] == "0.0.0.0"
    assert container["livenessProbe"]["httpGet"] == {"path": "/healthz", "port": port["name"]}
    assert container["startupProbe"]["httpGet"] == {"path": "/healthz", "port": port["name"]}
    assert container["readinessProbe"]["httpGet"] == {"path": "/readyz", "port": port["name"]}
    kinds = manifests()
    assert kinds["Service"]["spec"]["ports"][0]["targetPort"] == port["name"]
    selector = kinds["Service"]["spec"]["selector"]
    labels = kinds["Deployment"]["spec"]["template"]["metadata"]["labels"]
    assert selector.items() <= labels.items()
    target = kinds["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"]
    assert (target["kind"], target["name"]) == (
        "Deployment",
        kinds["Deployment"]["metadata"]["name"],
    )
    assert compose_service()["ports"] == [f"127.0.0.1:8000:{port['containerPort']}"]


def test_grace_periods_outlast_the_drain() -> None:
    shutdown = float(kubernetes_env()["UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S"])
    pod = manifests()["Deployment"]["spec"]["template"]["spec"]
    pre_stop = float(api_container()["lifecycle"]["preStop"]["exec"]["command"][1])
    assert pod["terminationGracePeriodSeconds"] >= pre_stop + shutdown + 2
    assert seconds(compose_service()["stop_grace_period"]) >= shutdown + 2


def test_resources_match_the_memory_budget() -> None:
    resources = api_container()["resources"]
    assert resources["requests"]["memory"] == MEMORY_BUDGET
    limit_mb = mebibytes(resources["limits"]["memory"])
    assert limit_mb >= mebibytes(MEMORY_BUDGET)
    env = kubernetes_env()
    in_flight_mb = float(env["UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB"]) * int(
        env["UNSTEADY_FRAMES_MAX_CONCURRENT"]
    )
    assert in_flight_mb + BASELINE_MB <= limit_mb, "concurrent requests may exceed the limit"
    compose = compose_service()["deploy"]["resources"]
    assert mebibytes(compose["reservations"]["memory"]) == mebibytes(MEMORY_BUDGET)
    assert mebibytes(compose["limits"]["memory"]) == limit_mb
    assert float(compose["limits"]["cpus"]) == float(resources["limits"]["cpu"])
    (tmp,) = manifests()["Deployment"]["spec"]["template"]["spec"]["volumes"]
    assert "medium" not in tmp["emptyDir"], "spooled answers in /tmp would count as memory"
    security = manifests()["Deployment"]["spec"]["template"]["spec"]["securityContext"]
    user = re.search(r"^USER (\d+)", (ROOT / "Dockerfile").read_text(), re.MULTILINE)
    assert user
    assert security["runAsUser"] == int(user[1])
