#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Publication figures and tables from a jointbench results folder (DIR/runs.csv).

    /usr/bin/python3 paper/figures.py DIR [--reference FILE.json]
                                             (or: jointbench figures DIR, jointbench race)

writes
    DIR/figures/convergence_<case>.pdf|png   error vs N, one line per solver (tightest
                                             converged tolerance per N), slope-2 guide
    DIR/figures/work_precision_<case>.pdf|png  error vs wall time, all converged runs
    DIR/tables/orders.tex                    observed order per case and solver (booktabs)
    DIR/tables/fastest.tex                   fastest solver per case at error <= 1e-4
    DIR/figures/race.pdf|png                 with --reference: the work-precision race, one
                                             panel per case, each method's Pareto front, the
                                             overall front and the reference code's points
                                             (data/reference/beamdyn.json; bench/harness/race.h)
Only Debian's python3-matplotlib is needed (run with /usr/bin/python3).
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["pdf.fonttype"] = 42  # TrueType fonts embedded
matplotlib.rcParams["ps.fonttype"] = 42
import matplotlib.pyplot as plt  # noqa: E402
import json  # noqa: E402

FLOOR = 1e-12


def read_rows(folder):
    path = os.path.join(folder, "runs.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("elements", "iterations", "repetitions", "jobs", "index"):
            r[k] = int(r[k])
        for k in ("tolerance", "wall_seconds", "error", "residual", "energy"):
            r[k] = float(r[k])
    return rows


def best_per_mesh(rows, case, solver):
    best = {}
    for r in rows:
        if r["case"] != case or r["solver"] != solver or r["status"] != "converged":
            continue
        if not math.isfinite(r["error"]):
            continue
        n = r["elements"]
        if n not in best or r["tolerance"] < best[n]["tolerance"]:
            best[n] = r
    return [best[n] for n in sorted(best)]


def order(points):
    pts = [(math.log(p["elements"]), math.log(p["error"])) for p in points if p["error"] > FLOOR]
    if len(pts) < 2:
        return None
    n = len(pts)
    sx = sum(x for x, _ in pts)
    sy = sum(y for _, y in pts)
    sxx = sum(x * x for x, _ in pts)
    sxy = sum(x * y for x, y in pts)
    return -(n * sxy - sx * sy) / (n * sxx - sx * sx)


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def save(fig, folder, name):
    for ext in ("pdf", "png"):
        final = os.path.join(folder, "figures", f"{name}.{ext}")
        fig.savefig(final + ".tmp", format=ext, dpi=300,
                    bbox_inches="tight")
        os.replace(final + ".tmp", final)  # atomic: never a half-written figure
    plt.close(fig)


def convergence_figure(rows, case, solvers, folder):
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    drawn = False
    for s in solvers:
        pts = [p for p in best_per_mesh(rows, case, s) if p["error"] > 0]
        if pts:
            ax.loglog([p["elements"] for p in pts], [p["error"] for p in pts], "o-", label=s)
            drawn = True
    if not drawn:
        plt.close(fig)
        return
    ns = sorted({r["elements"] for r in rows if r["case"] == case})
    if len(ns) >= 2:
        ref = [r for r in rows if r["case"] == case and r["status"] == "converged"
               and math.isfinite(r["error"]) and r["error"] > FLOOR]
        if ref:
            e0 = max(r["error"] for r in ref if r["elements"] == min(r2["elements"] for r2 in ref))
            n0 = min(r["elements"] for r in ref)
            ax.loglog(ns, [e0 * (n0 / n) ** 2 for n in ns], "k--", lw=0.8, label="order 2")
    ax.set_xlabel("elements per beam N")
    ax.set_ylabel("error")
    ax.set_title(case, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", lw=0.3)
    save(fig, folder, f"convergence_{case}")


def work_precision_figure(rows, case, solvers, folder):
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    drawn = False
    for s in solvers:
        pts = [r for r in rows if r["case"] == case and r["solver"] == s
               and r["status"] == "converged" and math.isfinite(r["error"]) and r["error"] > 0
               and r["wall_seconds"] > 0]
        if pts:
            ax.loglog([p["wall_seconds"] for p in pts], [p["error"] for p in pts], "o",
                      ms=3, label=s)
            drawn = True
    if not drawn:
        plt.close(fig)
        return
    ax.set_xlabel("wall time per solve [s]")
    ax.set_ylabel("error")
    ax.set_title(case, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", lw=0.3)
    save(fig, folder, f"work_precision_{case}")


RACE_CASES = ["curved-cantilever-45-600-ks", "pure-bending-72", "elastica-60", "two-link-pivot"]
RACE_TITLES = {"curved-cantilever-45-600-ks": "45° arc, tip force 600",
               "pure-bending-72": "72° roll-up, end moment",
               "elastica-60": "elastica, tip rotation 60°",
               "two-link-pivot": "two links on a pivot (two_link_pivot.yaml)"}
ROUNDING = 1e-13  # the error floor of double precision on these cases (|dr|/L)


def pareto(points):
    """The lower-left front of (time, error) points: each faster than every more accurate one."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def read_reference(path):
    with open(path) as f:
        j = json.load(f)
    return j["name"], {c: [(p["seconds"], p["error"]) for p in pts] for c, pts in j["cases"].items()}


def race_figure(rows, reference, folder):
    name, ref = reference
    cases = [c for c in RACE_CASES if any(r["case"] == c for r in rows)]
    if not cases:
        return
    methods = list(dict.fromkeys(r["solver"] for r in rows if r["case"] in cases))
    markers = "os^vD<>phx*+"
    styles = ["-", "--", ":", "-."]
    fig, axes = plt.subplots(2, 2, figsize=(7.0, 5.6), squeeze=False)
    handles = {}
    for ax, c in zip(axes.flat, cases):
        everything = []
        for k, m in enumerate(methods):
            pts = [(r["wall_seconds"], max(r["error"], ROUNDING)) for r in rows
                   if r["case"] == c and r["solver"] == m and r["status"] == "converged"
                   and math.isfinite(r["error"]) and r["wall_seconds"] > 0]
            everything += pts
            front = pareto(pts)
            if not front:
                continue
            (h,) = ax.loglog([t for t, _ in front], [e for _, e in front],
                             linestyle=styles[k % len(styles)], marker=markers[k % len(markers)],
                             ms=3, lw=0.8, color=str(0.55 * (k % 5) / 4), label=m)
            handles.setdefault(m, h)
        front = pareto(everything)
        if front:
            (h,) = ax.loglog([t for t, _ in front], [e for _, e in front], color="0.75", lw=4,
                             zorder=0, solid_capstyle="round", label="jointbench Pareto front")
            handles.setdefault("front", h)
        if c in ref:
            pts = sorted(ref[c])
            (h,) = ax.loglog([t for t, _ in pts], [e for _, e in pts], "k*-", ms=8, lw=1.2,
                             label=f"{name} (reference)")
            handles.setdefault("ref", h)
        ax.axhline(ROUNDING, color="k", lw=0.6, ls=(0, (1, 2)))
        ax.text(ax.get_xlim()[1] / 1.2, ROUNDING * 1.8, "rounding floor", fontsize=6, ha="right")
        ax.set_title(RACE_TITLES.get(c, c), fontsize=8)
        ax.set_xlabel("solve time [s] (median of repetitions)", fontsize=7)
        ax.set_ylabel("error (case measure)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(True, which="major", lw=0.3)
    for ax in list(axes.flat)[len(cases):]:
        ax.axis("off")
    fig.legend(list(handles.values()), list(handles.keys()) if False else
               [h.get_label() for h in handles.values()], loc="lower center", ncol=3,
               fontsize=6, frameon=False)
    fig.tight_layout(rect=(0, 0.16, 1, 1))
    save(fig, folder, "race")


def tex_escape(s):
    return s.replace("_", r"\_")


def orders_table(rows, cases, solvers, folder):
    lines = [r"\begin{tabular}{l" + "r" * len(solvers) + "}", r"\toprule",
             "case & " + " & ".join(tex_escape(s) for s in solvers) + r" \\", r"\midrule"]
    for c in cases:
        cells = []
        for s in solvers:
            pts = best_per_mesh(rows, c, s)
            o = order(pts)
            if pts and all(p["error"] <= FLOOR for p in pts):
                cells.append("exact")
            else:
                cells.append("--" if o is None else f"{o:.2f}")
        lines.append(tex_escape(c) + " & " + " & ".join(cells) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    write_atomically(os.path.join(folder, "tables", "orders.tex"), "\n".join(lines))


def fastest_table(rows, cases, folder, level=1e-4):
    lines = [r"\begin{tabular}{llrrr}", r"\toprule",
             r"case & fastest solver & $N$ & tolerance & time [s] \\", r"\midrule"]
    for c in cases:
        ok = [r for r in rows if r["case"] == c and r["status"] == "converged"
              and math.isfinite(r["error"]) and r["error"] <= level]
        if not ok:
            lines.append(tex_escape(c) + r" & -- & & & \\")
            continue
        b = min(ok, key=lambda r: r["wall_seconds"])
        lines.append(f"{tex_escape(c)} & {tex_escape(b['solver'])} & {b['elements']} & "
                     f"{b['tolerance']:.0e} & {b['wall_seconds']:.3g} \\\\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    write_atomically(os.path.join(folder, "tables", "fastest.tex"), "\n".join(lines))


def main(argv):
    args = argv[1:]
    reference = None
    if "--reference" in args:
        i = args.index("--reference")
        if i + 1 >= len(args):
            sys.stderr.write(__doc__)
            return 2
        try:
            reference = read_reference(args[i + 1])
        except (OSError, KeyError, ValueError) as e:
            sys.stderr.write(f"{args[i + 1]}:0: cannot be read as reference points "
                             f"({{\"name\", \"cases\": {{CASE: [{{\"error\", \"seconds\"}}]}}}}): {e}\n")
            return 2
        del args[i:i + 2]
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return 2
    folder = args[0]
    try:
        rows = read_rows(folder)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"{folder}/runs.csv:0: cannot be read as a jointbench runs.csv: {e}\n")
        return 2
    os.makedirs(os.path.join(folder, "figures"), exist_ok=True)
    os.makedirs(os.path.join(folder, "tables"), exist_ok=True)
    cases = list(dict.fromkeys(r["case"] for r in rows))
    solvers = list(dict.fromkeys(r["solver"] for r in rows))
    for c in cases:
        convergence_figure(rows, c, solvers, folder)
        work_precision_figure(rows, c, solvers, folder)
    if reference:
        race_figure(rows, reference, folder)
    orders_table(rows, cases, solvers, folder)
    fastest_table(rows, cases, folder)
    print(f"{len(rows)} runs -> {folder}/figures, {folder}/tables")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
