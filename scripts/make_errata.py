"""Write ``docs/errata.md`` and ``docs/figures/errata.png`` from ``POST /v1/errata``'s answers.

Usage::

    python scripts/make_errata.py           # rewrite the page and the figure
    python scripts/make_errata.py --check   # exit 1 if the page is out of date

Every number on the page comes from the endpoint's answer for the report's
example (100 samples) and for ``examples/mav_data.txt`` uploaded with the
report's fit degrees and read as the report's code reads it; a test
(``tests/project/test_errata_doc.py``) regenerates the page and fails when it
differs from the committed one.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "errata.md"
FIGURE = ROOT / "docs" / "figures" / "errata.png"
MAV_DATA = ROOT / "examples" / "mav_data.txt"
COMMAND = "python scripts/make_errata.py"
ROUNDING = 1e-13
"""Differences below this are rounding; the page says so rather than print noise."""

COMPARISONS = (
    ("approaches", "V vs VI"),
    ("transport_vs_truth", "V vs truth"),
    ("direct_vs_truth", "VI vs truth"),
)
"""Each comparison in the answer and its heading (the report's sections V and VI)."""
COLUMNS = tuple(
    (quantity, comparison, f"{quantity[0]}: {heading}")
    for quantity in ("velocity", "acceleration")
    for comparison, heading in COMPARISONS
)
"""The table's columns: (quantity, comparison, heading), velocity's then acceleration's."""


def answers(figure: bool = False) -> tuple[dict[str, Any], dict[str, Any], bytes | None]:
    """Ask the endpoint: the report's example, the report's data file as published.

    With ``figure``, also the PNG of ``POST /v1/figures/errata`` for the report's example.
    """
    sys.path.insert(0, str(ROOT))
    from fastapi.testclient import TestClient

    from unsteady_frames.core.examples import REPORT_MAV, REPORT_MOTHERSHIP
    from unsteady_frames.service.api.app import create_app

    mothership = {"position": list(REPORT_MOTHERSHIP)}
    body = {"mothership": mothership, "mav": {"position": list(REPORT_MAV)}}
    with TestClient(create_app()) as client:
        report = client.post("/v1/errata", json=body)
        upload = client.post(
            "/v1/errata/upload",
            params={"data_reading": "published"},
            data={
                "request": json.dumps(
                    {"mothership": mothership, "mav": {"fit": {"degree": [4, 7, 2]}}}
                )
            },
            files={"mav_file": ("mav_data.txt", MAV_DATA.read_bytes(), "text/plain")},
        )
        image = client.post("/v1/figures/errata", json=body) if figure else None
    for response in (report, upload, image):
        if response is not None:
            response.raise_for_status()
    return report.json(), upload.json(), None if image is None else image.content


def number(value: float | None) -> str:
    """Format a discrepancy for the page: 3 significant digits, "< 1e-13" at rounding level."""
    if value is None:
        return "n/a"
    if value < ROUNDING:
        return "< 1e-13"
    return f"{value:.3g}"


def _table(answer: dict[str, Any]) -> list[str]:
    header = "| Variant (errors left in) | " + " | ".join(c[2] for c in COLUMNS) + " | a peaks at |"
    lines = [header, "|" + "---|" * (len(COLUMNS) + 2)]
    for row in answer["ablation"]["rows"]:
        cells = [number(row[q][c]["max_rel"]) for q, c, _ in COLUMNS]
        peak = row["acceleration"]["transport_vs_truth"]
        where = (
            "(rounding)"
            if (peak["max_rel"] or 0.0) < ROUNDING
            else f"t = {peak['at_time']:.4g} (sample {peak['at_index']})"
        )
        errors = ", ".join(row["errors_in"]) or "none"
        lines.append(f"| **{row['label']}** ({errors}) | " + " | ".join(cells) + f" | {where} |")
    return lines


def _rows(answer: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {row["label"]: row for row in answer["ablation"]["rows"]}


def _pair(row: dict[str, Any], comparison: str) -> str:
    v = number(row["velocity"][comparison]["max_rel"])
    a = number(row["acceleration"][comparison]["max_rel"])
    return f"v {v}, a {a}"


def _effect(answer: dict[str, Any], name: str) -> str:
    rows = _rows(answer)
    published, fixed, only = rows["published"], rows[f"fixed: {name}"], rows[f"only: {name}"]

    return (
        f"Fixed alone, the report's two approaches disagree by {_pair(fixed, 'approaches')} "
        f"(published: {_pair(published, 'approaches')}) and its transport theorem is off the "
        f"truth by {_pair(fixed, 'transport_vs_truth')} (published: "
        f"{_pair(published, 'transport_vs_truth')}). Left in alone, the approaches disagree by "
        f"{_pair(only, 'approaches')}, and the transport theorem is off by "
        f"{_pair(only, 'transport_vs_truth')}."
    )


def _ratio(answer: dict[str, Any]) -> tuple[float, float, float, float]:
    published = answer["published"]
    ratio = np.array(published["speed"]["transport"]) / np.array(published["speed"]["direct"])
    time = np.array(published["time"])
    return (
        float(ratio.min()),
        float(time[ratio.argmin()]),
        float(ratio.max()),
        float(time[ratio.argmax()]),
    )


def _omega_signs(answer: dict[str, Any]) -> dict[str, Any]:
    """Where the report's w is -omega, (w1, w2, -w3) of omega, or neither, and why."""
    w = np.array(answer["published"]["angular_velocity"])
    published_time = np.array(answer["published"]["time"])
    # The truth at the published times: the corrected omega on the grid as given differs
    # only at a moved first sample, which is left out of the count.
    omega = np.array(answer["corrected"]["frame_motion"]["angular_velocity"]["darboux"])
    same_time = published_time == np.array(answer["time"])
    w, omega = w[same_time], omega[same_time]
    scale = np.linalg.norm(omega, axis=1)
    close = lambda x: np.linalg.norm(w - x, axis=1) <= 1e-9 * scale  # noqa: E731
    negative = close(-omega)
    flipped = close(omega * np.array([1.0, 1.0, -1.0]))
    neither = ~negative & ~flipped
    g33 = np.array(answer["corrected"]["frame_motion"]["rotation"])[same_time, 2, 2]
    magnitude = np.linalg.norm(w[neither], axis=1) / scale[neither]
    return {
        "negative": int(negative.sum()),
        "flipped": int(flipped.sum()),
        "neither": int(neither.sum()),
        "counted": int(w.shape[0]),
        "neither_where_g33_negative": bool(np.array_equal(neither, g33 < 0)),
        "magnitude": (float(magnitude.min()), float(magnitude.max())) if neither.any() else None,
    }


def _pointwise(answer: dict[str, Any]) -> dict[str, float]:
    """Largest |x_V - x_VI| / |x_truth| at one sample, as published (v and a)."""
    published, corrected = answer["published"], answer["corrected"]["mav"]
    moved = np.array(published["time"]) != np.array(answer["time"])
    out = {}
    for key, name in (("v", "velocity"), ("a", "acceleration")):
        delta = np.array(published[name]["transport"]) - np.array(published[name]["direct"])
        truth = np.array(corrected[name]["direct"])
        ratio = np.linalg.norm(delta, axis=1) / np.linalg.norm(truth, axis=1)
        out[key] = float(ratio[~moved].max())
    return out


def render(report: dict[str, Any], upload: dict[str, Any]) -> str:
    """Write the page's Markdown from the two answers."""
    errors = {e["name"]: e for e in upload["ablation"]["errors"]}
    low, t_low, high, t_high = _ratio(report)
    signs = _omega_signs(report)
    where = (
        "exactly the samples where G33 < 0, where its `atan` puts theta off by pi"
        if signs["neither_where_g33_negative"]
        else "not only where its `atan` puts theta off by pi"
    )
    magnitude = signs["magnitude"] or (1.0, 1.0)
    rows = _rows(report)
    pointwise = _pointwise(report)
    lines = [
        "# The report's method as published, beside the corrected one",
        "",
        f"<!-- Generated by `{COMMAND}` from the answers of POST /v1/errata; do not edit. -->",
        "",
        "The course report this project grew from computes the MAV's velocity and",
        'acceleration two ways and finds they disagree (its Fig. 5, a "scaling',
        'discrepancy"). `POST /v1/errata` reproduces its formulas on purpose',
        "([`unsteady_frames.core.published`](reference/core.published.md)), beside the",
        "corrected ones, and measures what each of its",
        "errors does. Every number below is from that endpoint's answer; a test",
        "regenerates this page and fails when it changes.",
        "",
        "## How it is measured",
        "",
        f"- Metric: {report['ablation']['metric']}.",
        "- V is the report's section V (its transport theorem), VI its section VI",
        "  (direct differentiation of its r); the truth is the corrected direct derivative.",
        "- Variants: the report as published, each error fixed alone, each left in",
        "  alone, and all fixed. A variant keeping the atan error runs where the report",
        "  does, with its first sample moved from t = 0 to 1e-4; the others on the grid",
        "  as given.",
        "- Fixing error 4 alone means mapping the body rates to GS components by Q",
        "  while keeping the report's angles; fixing 3 alone means correct angles whose",
        "  (Frenet) body rates are still used as GS components. Only both together give",
        "  the frame's angular velocity.",
        "",
        "## The report's example (100 samples on [0, 2 pi])",
        "",
        *_table(report),
        "",
        "![The report's Fig. 5 as published and corrected, and the ablation](figures/errata.png)",
        "",
        "The truth's largest |v| and |a| lie at the sharp turn near t = 4.7, where the",
        "frame rotates fastest (the smallest sine of the angle between R' and R'' is",
        "0.094 there), so most peaks sit at samples 74 and 75; the figures depend on",
        "where the grid's samples fall around it.",
        "",
        "## Each error",
        "",
    ]
    for name in ("transpose", "full_position", "euler_atan", "omega_components"):
        e = errors[name]
        lines += [
            f"### {e['number']}. {e['title']} (`{name}`)",
            "",
            f"- Published: `{e['published']}`",
            f"- Corrected: `{e['corrected']}`",
            f"- Why: {e['why']}",
            f"- Measured: {_effect(report, name)}",
            "",
        ]
    data = _rows(upload)
    data_only = _pair(data["only: data_column"], "transport_vs_truth")
    data_fixed = _pair(data["fixed: data_column"], "approaches")
    e = errors["data_column"]
    lines += [
        f"### {e['number']}. {e['title']} (`data_column`)",
        "",
        f"- Published: `{e['published']}`",
        f"- Corrected: `{e['corrected']}`",
        f"- Why: {e['why']}",
        "- Measured on `examples/mav_data.txt` (60 noisy samples of the report's rbar),",
        "  fitted with the report's degrees (4, 7, 2) and uploaded with",
        "  `data_reading=published`: left in alone, the two approaches still agree (v",
        f"  {number(data['only: data_column']['velocity']['approaches']['max_rel'])}), since"
        " both read the same wrong column, but the transport theorem is off the",
        f"  truth by {data_only}. Fixed alone (the four formula errors left in), the",
        f"  approaches disagree by {data_fixed}.",
        "",
        "The whole table for that upload:",
        "",
        *_table(upload),
        "",
        '## What Fig. 5\'s "scaling discrepancy" is',
        "",
        "- Not a scale factor: the report's speed from section V over its speed from",
        f"  section VI ranges from {low:.2f} (t = {t_low:.3f}) to {high:.2f} (t = {t_high:.3f})",
        "  over the 100 samples. (An earlier note said 0.12 to 4.5; the 0.12 is not",
        "  reproduced.)",
        "- The report's omega (its `wbf`, used as GS components) equals -omega at",
        f"  {signs['negative']} of the {signs['counted']} samples compared (the moved first",
        f"  one left out), (omega_1, omega_2, -omega_3) at {signs['flipped']}, and neither at",
        f"  {signs['neither']}: {where}. There the body-rate formula mixes signs inside",
        f"  each component, and its magnitude is {magnitude[0]:.2f} to {magnitude[1]:.2f}",
        "  times the frame's (math.md's section 8 says the magnitude is always right).",
        "- All four fixed, the approaches agree to rounding: v "
        f"{number(rows['corrected']['velocity']['approaches']['max_rel'])}, a "
        f"{number(rows['corrected']['acceleration']['approaches']['max_rel'])}.",
        "",
        "## Issue 14's figures",
        "",
        "Issue 14 quotes, for the same example, 5.4x (v) and 9.0x (a) between the",
        "approaches as published, 4.0x and 8.1x against the truth, 4.1x and 6.9x with",
        'the transpose alone fixed, and "v exact, a 6.2x" with the transpose and the',
        "omega frame fixed. This page measures "
        f"{number(rows['published']['velocity']['approaches']['max_rel'])}, "
        f"{number(rows['published']['acceleration']['approaches']['max_rel'])}, "
        f"{number(rows['published']['velocity']['transport_vs_truth']['max_rel'])}, "
        f"{number(rows['published']['acceleration']['transport_vs_truth']['max_rel'])}, "
        f"{number(rows['fixed: transpose']['velocity']['approaches']['max_rel'])}, "
        f"{number(rows['fixed: transpose']['acceleration']['approaches']['max_rel'])} and",
        f"v {number(rows['only: full_position']['velocity']['approaches']['max_rel'])},"
        f" a {number(rows['only: full_position']['acceleration']['approaches']['max_rel'])}",
        '(the row `only: full_position`: "the omega frame fixed" needs errors 3 and 4',
        "fixed together). The report's MATLAB transcribed sample by sample in mpmath",
        "(`tests/support/matlab_reference.py`) gives this page's figures to 1e-12. Pointwise",
        "measures come closer to the issue's for v but not for a: the largest",
        f"|v_V - v_VI| / |v_truth| at one sample is {pointwise['v']:.3g} and of a"
        f" {pointwise['a']:.3g}.",
        "Checked while writing this page (not regenerated): the report's text formulas",
        "where they differ from its code (theta with -G33, the sin(psi) typo in omega's",
        "second component) and a 1000-sample grid move the published v figure by less",
        "than 0.4 and never above 2. How the issue's figures were computed is not",
        "recorded, so the difference stays unexplained.",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Write (or, with ``--check``, compare) docs/errata.md and its figure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare instead of writing")
    args = parser.parse_args(argv)
    report, upload, image = answers(figure=not args.check)
    text = render(report, upload)
    if args.check:
        if PAGE.exists() and PAGE.read_text(encoding="utf-8") == text:
            return 0
        print(f"{PAGE.relative_to(ROOT)} is out of date; run: {COMMAND}")
        return 1
    PAGE.write_text(text, encoding="utf-8")
    assert image is not None
    FIGURE.write_bytes(image)
    print(
        f"wrote {PAGE.relative_to(ROOT)}, {FIGURE.relative_to(ROOT)} ({len(image) / 1000:.0f} kB)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
