"""GET /metrics: Prometheus text, counting what the README says it counts."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from prometheus_client.parser import text_string_to_metric_families

from unsteady_frames.service.api.app import create_app
from unsteady_frames.service.ops.metrics import EXPOSITION, REGISTRY
from unsteady_frames.service.schemas.examples import REPORT_EXAMPLE

Sample = tuple[str, tuple[tuple[str, str], ...]]


@pytest.fixture(autouse=True)
def uncached_metrics(monkeypatch: pytest.MonkeyPatch) -> None:
    """Render every scrape anew: these tests count what happened between two scrapes."""
    monkeypatch.setattr(EXPOSITION, "max_age_s", 0.0)


def scrape(client: TestClient) -> dict[Sample, float]:
    response = client.get("/metrics")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("text/plain")
    values: dict[Sample, float] = {}
    for family in text_string_to_metric_families(response.text):
        for sample in family.samples:
            values[(sample.name, tuple(sorted(sample.labels.items())))] = sample.value
    return values


def value(values: dict[Sample, float], name: str, **labels: str) -> float:
    return values.get((name, tuple(sorted(labels.items()))), 0.0)


def test_requests_samples_and_latency_are_counted(client: TestClient) -> None:
    before = scrape(client)
    body = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 37}}
    assert client.post("/v1/analyses", json=body).status_code == 200
    assert client.post("/v1/analyses", json=body).status_code == 200
    after = scrape(client)
    route = {"method": "POST", "route": "/v1/analyses"}
    requests = "unsteady_frames_http_requests_total"
    assert (
        value(after, requests, **route, status="200")
        - value(before, requests, **route, status="200")
        == 2
    )
    samples = "unsteady_frames_samples_analysed_total"
    assert value(after, samples) - value(before, samples) == 2 * 37
    count = "unsteady_frames_http_request_duration_seconds_count"
    assert value(after, count, **route) - value(before, count, **route) == 2
    # The second identical request compiled nothing: both trajectories came from the cache.
    hits = "unsteady_frames_compile_cache_hits_total"
    assert value(after, hits) - value(before, hits) >= 2


def test_refusals_are_counted_by_problem_type_and_status(client: TestClient) -> None:
    before = scrape(client)
    too_many = {**REPORT_EXAMPLE, "time": {"start": 0, "stop": 1, "samples": 10**9}}
    assert client.post("/v1/analyses", json=too_many).status_code == 422
    too_large = client.post(
        "/v1/analyses", content=b" " * 3_000_000, headers={"content-type": "application/json"}
    )
    assert too_large.status_code == 413
    assert client.get("/no/such/path/12345").status_code == 404
    after = scrape(client)
    problems = "unsteady_frames_problems_total"
    base = "https://unsteady-frames.dev/problems/"
    for kind, status in (("validation-error", "422"), ("body-too-large", "413")):
        labels = {"type": base + kind, "status": status}
        assert value(after, problems, **labels) - value(before, problems, **labels) == 1, kind
    blank = {"type": "about:blank", "status": "404"}
    assert value(after, problems, **blank) - value(before, problems, **blank) == 1
    unmatched = {"method": "GET", "route": "unmatched", "status": "404"}
    requests = "unsteady_frames_http_requests_total"
    assert value(after, requests, **unmatched) - value(before, requests, **unmatched) == 1
    assert not any("12345" in str(labels) for _, labels in after)


def test_route_label_is_the_template(client: TestClient) -> None:
    client.post("/v1/figures/kinematics?width=300&height=200", json=REPORT_EXAMPLE)
    values = scrape(client)
    labels = {"method": "POST", "route": "/v1/figures/{name}", "status": "200"}
    assert value(values, "unsteady_frames_http_requests_total", **labels) >= 1
    assert value(values, "process_resident_memory_bytes") > 0


def test_a_crash_is_counted_as_a_500_problem() -> None:
    app = create_app()

    @app.get("/crash")
    def crash() -> None:
        raise RuntimeError("boom")

    labels = {"method": "GET", "route": "/crash", "status": "500"}
    problem = {"type": "about:blank", "status": "500"}
    before_requests = REGISTRY.get_sample_value("unsteady_frames_http_requests_total", labels) or 0
    before_problems = REGISTRY.get_sample_value("unsteady_frames_problems_total", problem) or 0
    with TestClient(app, raise_server_exceptions=False) as client:
        response = client.get("/crash")
    assert response.status_code == 500
    assert response.headers["content-type"] == "application/problem+json"
    after_requests = REGISTRY.get_sample_value("unsteady_frames_http_requests_total", labels)
    after_problems = REGISTRY.get_sample_value("unsteady_frames_problems_total", problem)
    assert after_requests == before_requests + 1
    assert after_problems == before_problems + 1
