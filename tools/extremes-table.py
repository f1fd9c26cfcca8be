#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The extremes table of docs/extremes-table.md from a results folder of data/suites/extremes.yaml.

    /usr/bin/python3 tools/extremes-table.py results/extremes > docs/extremes-table.md

One row per case or scene and solver; one cell per (N, tolerance): iterations, solve time,
error (the case's measure, or the tip against the shooting reference for scenes: |dr|/L),
and the branch: "stable" (0 negative eigenvalues of the reduced tangent) or "unstable (k)".
A run that did not converge shows its status instead of the iterations."""
import csv
import math
import os
import sys
from collections import defaultdict


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    path = os.path.join(argv[1], "runs.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cells = defaultdict(dict)
    keys = []
    for r in rows:
        name = os.path.basename(r["case"])
        if name.endswith(".yaml"):
            name = name[: -len(".yaml")]
        k = (int(r["elements"]), float(r["tolerance"]))
        if k not in keys:
            keys.append(k)
        err = float(r["error"])
        neg = int(r.get("negative_eigenvalues", "-1") or -1)
        zero = int(r.get("zero_eigenvalues", "-1") or -1)
        branch = "" if neg < 0 else ("stable" if neg == 0 else f"unstable ({neg})")
        if neg == 0 and zero > 0:
            branch = f"neutral ({zero})"  # a family of equilibria (solvers/linalg/zero_modes.h)
        head = r["iterations"] + " it" if r["status"] == "converged" else "**" + r["status"] + "**"
        text = f"{head}, {1e3 * float(r['wall_seconds']):.3g} ms"
        if math.isfinite(err):
            text += f", {err:.1e}"
        if branch:
            text += ", " + branch
        cells[(name, r["solver"])][k] = (r["status"] == "converged", text)
    keys.sort()
    total = defaultdict(lambda: [0, 0])
    for (name, solver), c in cells.items():
        for k, (ok, _) in c.items():
            total[(solver, k[1])][0] += ok
            total[(solver, k[1])][1] += 1
    out = ["# The extremes table", "",
           "`jointbench run data/suites/extremes.yaml --out results/extremes` then "
           "`/usr/bin/python3 tools/extremes-table.py results/extremes`; every solver with its "
           "default options. A cell: iterations (or the status when not converged), solve time, "
           "error (the case's measure; for scenes |Δr_tip|/L against the shooting reference of "
           "the scene), the branch from the inertia of the reduced tangent.", "",
           "Converged runs per solver and tolerance:", "",
           "| solver | " + " | ".join(f"tol {t:.0e}" for t in sorted({k[1] for k in keys})) + " |",
           "|---|" + "---|" * len({k[1] for k in keys})]
    for solver in dict.fromkeys(s for _, s in cells):
        out.append(f"| {solver} | " + " | ".join(
            f"{total[(solver, t)][0]} / {total[(solver, t)][1]}"
            for t in sorted({k[1] for k in keys})) + " |")
    out += ["", "| case or scene | solver | " + " | ".join(f"N = {n}, tol {t:.0e}" for n, t in keys)
            + " |", "|---|---|" + "---|" * len(keys)]
    for (name, solver), c in cells.items():
        out.append(f"| {name} | {solver} | " + " | ".join(c.get(k, (0, ""))[1] for k in keys) + " |")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
