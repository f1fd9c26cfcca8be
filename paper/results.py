# SPDX-License-Identifier: MIT
"""Reading DIR/runs.csv (columns: bench/harness/run_row.h) and what figures and tables share:
the family of a case, the best converged error per N, the fitted order, Pareto fronts."""
import csv
import math
import os

# The error floor of double precision on these cases (|dr|/L): errors below it are rounding,
# drawn at the floor and left out of the fitted slopes.
FLOOR = 1e-13

# The family of a case is the first row whose prefix starts its name; "other" when none does.
FAMILIES = (
    ("bending", ("pure-bending-", "cantilever-", "curved-")),
    ("jointed", ("two-link-", "rigid-links-", "pivot-", "prismatic-", "cylindrical-")),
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


def best_per_mesh(rows, case, method):
    """Per N, the converged run of `method` on `case` with the least error, sorted by N."""
    best = {}
    for r in converged(rows, case):
        if r["solver"] != method:
            continue
        n = r["elements"]
        if n not in best or r["error"] < best[n]["error"]:
            best[n] = r
    return [best[n] for n in sorted(best)]


def fitted_order(points):
    """-slope of the least-squares line of log(error) on log(N) over the points above FLOOR."""
    pts = [(math.log(p["elements"]), math.log(p["error"])) for p in points if p["error"] > FLOOR]
    if len(pts) < 2 or len({x for x, _ in pts}) < 2:
        return None
    n = len(pts)
    sx = sum(x for x, _ in pts)
    sy = sum(y for _, y in pts)
    sxx = sum(x * x for x, _ in pts)
    sxy = sum(x * y for x, y in pts)
    return -(n * sxy - sx * sy) / (n * sxx - sx * sx)


def pareto(points):
    """The lower-left front of (time, error) points: each faster than every more accurate one."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front
