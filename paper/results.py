# SPDX-License-Identifier: MIT
"""Reading a results folder: DIR/runs.csv (columns: bench/harness/run_row.h, read by name) and
DIR/summary.json (bench/harness/summary.h), and what figures and tables share: the family of a
case, the converged rows of a case, Pareto fronts. The observed orders, the cheapest run per
accuracy level, the rounding floor and the levels are summary.json's: nothing here computes them."""
import csv
import json
import math
import os

SUMMARY_FORMAT = 1  # the format_version of summary.json read here


class SummaryError(Exception):
    """summary.json missing, of another format, or not of this runs.csv; the message says how
    to regenerate it."""


# The family of a case is the first row whose prefix starts its name; "other" when none does.
FAMILIES = (
    ("bending", ("pure-bending-", "cantilever-", "curved-")),
    ("jointed", ("two-link-", "rigid-links-", "pivot-", "prismatic-", "cylindrical-",
                 "universal-", "ball-")),
    ("buckling", ("buckling-", "euler-", "spring-hinged-")),
    ("elastica", ("elastica-",)),
)
INT_COLUMNS = ("elements", "iterations", "repetitions", "jobs", "index")
FLOAT_COLUMNS = ("tolerance", "wall_seconds", "error", "residual", "energy")


def family(case):
    for name, prefixes in FAMILIES:
        if case.startswith(prefixes):
            return name
    return "other"


def read_rows(folder):
    with open(os.path.join(folder, "runs.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in INT_COLUMNS:
            r[k] = int(r[k])
        for k in FLOAT_COLUMNS:
            r[k] = float(r[k])
        for k in ("wall_seconds_min", "wall_seconds_max"):  # older files: the median
            r[k] = float(r[k]) if r.get(k) not in (None, "") else r["wall_seconds"]
    return rows


def converged(rows, case):
    return [r for r in rows if r["case"] == case and r["status"] == "converged"
            and math.isfinite(r["error"])]


def pareto(points):
    """The lower-left front of (time, error) points: each faster than every more accurate one."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def regenerate(folder):
    return (f"regenerate it from runs.csv with `jointbench summary {folder}` "
            f"(build/jointbench in a build of this checkout)")


class Summary:
    """DIR/summary.json: the error floor, the accuracy levels, per case the observed order of
    each method (with the meshes it was fitted on) and the cheapest run at each level."""

    def __init__(self, data):
        self.data = data
        self.floor = data["error_floor"]
        self.levels = list(data["accuracy_levels"])
        self.methods = list(data["methods"])
        self._cases = {c["case"]: c for c in data["cases"]}
        self.cases = list(self._cases)

    def order(self, case, method):
        """The "orders" entry of (case, method), None when the method has no row on the case."""
        c = self._cases.get(case)
        return next((o for o in c["orders"] if o["method"] == method), None) if c else None

    def cheapest(self, case):
        """[(level, run or None)] for every accuracy level; run: method, elements, tolerance,
        wall_seconds, error, index."""
        c = self._cases.get(case)
        return [(e["level"], e["run"]) for e in c["cheapest"]] if c else []


def read_summary(folder, rows=None):
    """DIR/summary.json as a Summary; with rows (of DIR/runs.csv), checks that it summarises
    that many. Raises SummaryError saying how to regenerate it."""
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        raise SummaryError(f"{path}: missing (a results folder from before summary.json); "
                           + regenerate(folder))
    try:
        with open(path) as f:
            data = json.load(f)
        version = data.get("format_version")
    except (OSError, ValueError, AttributeError) as e:
        raise SummaryError(f"{path}: not a summary.json ({e}); " + regenerate(folder))
    if version != SUMMARY_FORMAT:
        raise SummaryError(f"{path}: format_version {version}, paper/ reads {SUMMARY_FORMAT}; "
                           + regenerate(folder))
    if rows is not None and data["source"]["rows"] != len(rows):
        raise SummaryError(f"{path}: summarises {data['source']['rows']} rows, runs.csv has "
                           f"{len(rows)} (older than runs.csv); " + regenerate(folder))
    return Summary(data)
