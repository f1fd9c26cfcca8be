# SPDX-License-Identifier: MIT
"""The history report (`jointbench history report`, bench/history/history_report.h) opened in
headless Chromium (Debian's chromium): the page renders (a screenshot that is not blank and
shows the level colours) and its DOM, after the browser has parsed it, holds one chart per case
and one series per accuracy level with the expected number of points and flags.

The history: the quick suite's baseline (data/baselines/quick) stored twice, the second time
with one case's times tripled and their spread kept narrow, so that its cheapest point at each
level it reaches is slower beyond the noise band, and nothing else is.
"""
import csv
import os
import re
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
BASELINE = os.path.join(ROOT, "data", "baselines", "quick")
CHROMIUM = shutil.which("chromium")
LEVELS = [1e-4, 1e-6, 1e-8, 1e-10]
SLOW_CASE = "prismatic-stop-active"  # reaches every level in the baseline

# The flags of a headless Chromium run as root on a closed network: no sandbox (root), no GPU,
# and no background connections (each would be refused, slowly).
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--hide-scrollbars"]


def jointbench(*args):
    p = subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cheapest_reached(rows, case, level):
    """The cheapest converged row with error <= level (summary.h's rule), or None."""
    best = None
    for r in rows:
        if r["case"] != case or r["status"] != "converged":
            continue
        e = float(r["error"])
        if e == e and e <= level and (best is None or float(r["wall_seconds"]) <
                                      float(best["wall_seconds"])):
            best = r
    return best


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("history")
    first = tmp / "first"
    second = tmp / "second"
    shutil.copytree(BASELINE, first)
    shutil.copytree(BASELINE, second)
    rows = read_rows(first / "runs.csv")
    for r in rows:
        if r["case"] == SLOW_CASE:
            t = 3 * float(r["wall_seconds_max"])
            r["wall_seconds"] = repr(t)
            r["wall_seconds_min"] = repr(t)
            r["wall_seconds_max"] = repr(1.01 * t)
    with open(second / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    db = tmp / "history.sqlite"
    jointbench("history", "add", str(first), "--db", str(db))
    jointbench("history", "add", str(second), "--db", str(db))
    page = tmp / "report.html"
    jointbench("history", "report", str(page), "--db", str(db))
    return {"dir": tmp, "page": page, "rows": rows}


def chromium(*args):
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (tools/install-deps.sh --report installs it)")
    profile = args[0]
    p = subprocess.run([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args[1:]],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stdout


def test_dom_holds_one_chart_per_case_and_the_expected_series(report):
    dom = chromium(report["dir"] / "profile-dom", "--dump-dom", report["page"].as_uri())
    rows = report["rows"]
    cases = list(dict.fromkeys(r["case"] for r in rows))
    charts = re.findall(r'<svg class="history-chart" data-case="([^"]+)"', dom)
    assert charts == cases
    assert re.search(r'<body data-runs="2" data-cases="%d"' % len(cases), dom)
    # Per chart, per level: two points where the baseline reaches the level (both runs reach it,
    # the second has the same errors), none where it does not.
    sections = dom.split('<svg class="history-chart"')[1:]
    slower_expected = 0
    for case, svg in zip(cases, sections):
        for level in LEVELS:
            reached = cheapest_reached(rows, case, level) is not None
            m = re.search(r'data-level="%s" data-points="(\d+)"' % f"{level:.0e}", svg)
            assert m, (case, level)
            assert int(m.group(1)) == (2 if reached else 0), (case, level)
            if case == SLOW_CASE and reached:
                slower_expected += 1
        flagged = len(re.findall(r'class="point slower"', svg))
        assert flagged == (sum(cheapest_reached(rows, case, lv) is not None for lv in LEVELS)
                           if case == SLOW_CASE else 0), case
    assert slower_expected > 0
    assert re.search(r'data-regressions="%d"' % slower_expected, dom)


def test_screenshot_is_not_blank(report):
    import matplotlib.image as mpimg
    import numpy as np
    png = report["dir"] / "report.png"
    chromium(report["dir"] / "profile-shot", f"--screenshot={png}", "--window-size=1000,1400",
             report["page"].as_uri())
    image = mpimg.imread(png)
    assert image.shape[0] >= 1000 and image.shape[1] >= 900
    rgb = (image[:, :, :3] * 255).round().astype(int)
    non_white = np.any(rgb < 245, axis=2).mean()
    assert non_white > 0.02, non_white  # text, axes and series, not an empty page
    colours = {tuple(c) for c in rgb.reshape(-1, 3)[::7]}
    # The first two levels' series colours (history_report.cc), drawn with anti-aliasing: some
    # pixel within 12 of each in every channel.
    for hexcolour in ("#1f77b4", "#ff7f0e"):
        target = np.array([int(hexcolour[i:i + 2], 16) for i in (1, 3, 5)])
        assert np.any(np.all(np.abs(rgb - target) <= 12, axis=2)), hexcolour
    assert len(colours) > 20
