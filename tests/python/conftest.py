# SPDX-License-Identifier: MIT
"""pytest settings of tests/python.

JB_NO_SKIP=1 (set by .ci/run): a skipped test, or a test file skipped whole (importorskip),
fails the run. Every skip of these tests is for something missing (latexmk, python3-vtk9), which
CI installs: there, a skip would hide a test that did not run. The skips are listed by -rs
(CMakeLists.txt) with their reasons either way.
"""
import os

import pytest


def _no_skip():
    return os.environ.get("JB_NO_SKIP") == "1"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if _no_skip() and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped with JB_NO_SKIP=1 (a skip fails in CI): {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    report = outcome.get_result()
    if _no_skip() and report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"{collector.nodeid} skipped whole with JB_NO_SKIP=1: {reason}"
