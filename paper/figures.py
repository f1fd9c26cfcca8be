#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Publication figures and tables from a jointbench results folder (DIR/runs.csv).

    /usr/bin/python3 paper/figures.py DIR [--reference FILE.json] [--binary PATH] [--no-scenes]
                                             (or: jointbench figures DIR, jointbench race)

Every figure is DIR/figures/NAME.pdf (vector, TrueType fonts) and NAME.png (300 dpi), 3.5 in
or 7 in wide, in greyscale (markers and line styles). From runs.csv and DIR/summary.json (the
observed orders, the meshes they are fitted on and the rounding floor, bench/harness/summary.h;
a folder without it: `jointbench summary DIR` writes it from runs.csv):
    convergence_<family>        error against N, one panel per case of the family (bending,
                                jointed, buckling, elastica, other: results.FAMILIES), one
                                line per method through the meshes of its observed order,
                                minus that order (the slope) next to it, the rounding floor
                                dotted
    convergence_<case>          the same for one case (single column)
    work_precision_<family>     error against solve time, each method's runs and Pareto front,
                                the --reference points where the case has some
    work_precision_<case>       the same for one case (single column)
    race                        with --reference: the race of `jointbench race` (4 cases)
From solves of the binary (--binary, else $JB_BINARY, else ROOT/build/jointbench; skipped
with --no-scenes; paper/scene_figures.py):
    shapes_rollup, shapes_elastica, shapes_joints, shapes_3d, load_deflection_column,
    load_deflection_cantilever, solver_histories
Tables (paper/tables.py): DIR/tables/{accuracy,orders,cheapest,fastest,timings}.{tex,md}.
Only Debian's python3-matplotlib and python3-numpy are needed (run with /usr/bin/python3).
"""
import json
import math
import multiprocessing
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from style import DOUBLE, SINGLE, log_axis, method_style, plt, save  # noqa: E402  (first: it
# exits with a message naming python3-matplotlib when matplotlib is missing)
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator  # noqa: E402
from results import (FAMILIES, SummaryError, converged, family,  # noqa: E402
                     pareto, read_rows, read_summary)
import tables  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DODGE = 0.035     # markers of method k offset by exp(DODGE (k - mid)) in N: coinciding stay visible
JOBS = 2          # figures drawn at a time (processes)
LABEL_GAP = 0.085  # least vertical distance between two slope labels [axes fraction]


def log_limits(values, floor):
    """A log range holding every value and the floor, with a little margin."""
    hi = max([v for v in values if v > 0] + [floor * 10])
    return floor / 8, hi * 8


def spread_labels(ys, gap=LABEL_GAP):
    """Axes-fraction heights moved apart to at least `gap`, kept inside [0, 1], order kept."""
    order = sorted(range(len(ys)), key=lambda i: ys[i])
    out = list(ys)
    prev = -math.inf
    for i in order:
        out[i] = max(out[i], prev + gap)
        prev = out[i]
    over = max(out) - 0.97 if out else 0
    if over > 0:
        for i in order:
            out[i] -= over
    return out


def floor_line(ax, floor, text=True):
    (h,) = ax.plot([], [], color="k", lw=0.6, ls=(0, (1, 2)), label=f"rounding floor {floor:.0e}")
    ax.axhline(floor, color="k", lw=0.6, ls=(0, (1, 2)))
    if text:
        ax.text(0.02, floor * 2.2, "rounding floor", transform=ax.get_yaxis_transform(),
                fontsize=5.5, va="bottom")
    return h


def slope_text(entry):
    """The slope label of an "orders" entry of summary.json: minus the observed order."""
    if entry["status"] == "exact":
        return "at floor"
    return "--" if entry["order"] is None else f"{-entry['order']:.2f}".replace("-", "\u2212")


def convergence_panel(ax, summary, rows, case, methods):
    """Error against N for each method on one case, through the meshes of its observed order in
    summary.json; slopes written at the right of the panel."""
    floor = summary.floor
    lines, ends, drawn = {}, [], []
    mid = 0.5 * (len(methods) - 1)
    for k, m in enumerate(methods):
        entry = summary.order(case, m)
        pts = entry["points"] if entry else []
        if not pts:
            continue
        shift = math.exp(DODGE * (k - mid))
        ns = [p["elements"] * shift for p in pts]
        es = [max(p["error"], floor) for p in pts]
        drawn += es
        st = method_style(k)
        (lines[m],) = ax.loglog(ns, es, ms=3.2, lw=0.9, label=m, **st)
        ends.append((ns[-1], es[-1], slope_text(entry), k))
    ax.set_ylim(*log_limits(drawn, floor))
    all_n = sorted({r["elements"] for r in converged(rows, case)})
    if all_n:
        ax.set_xlim(min(all_n) / 1.35, max(all_n) * 1.35)
        ax.xaxis.set_major_locator(FixedLocator(all_n if len(all_n) <= 8 else all_n[::2]))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_locator(NullLocator())
    log_axis(ax.yaxis)
    floor_h = floor_line(ax, floor)
    slope_labels(ax, ends)
    ax.set_title(case)
    ax.set_xlabel("elements per beam N")
    ax.set_ylabel("error (relative)")
    ax.grid(True, which="major", lw=0.3)
    return lines, floor_h


def slope_labels(ax, ends):
    """Each line's slope right of the axes, pushed apart, with the line's marker and a leader."""
    if not ends:
        return
    to_axes = ax.transAxes.inverted()
    ys = [to_axes.transform(ax.transData.transform((x, y)))[1] for x, y, _, _ in ends]
    ax.text(1.03, 1.02, "slope", transform=ax.transAxes, fontsize=5.5, va="bottom")
    for (x, y, text, k), yl in zip(ends, spread_labels(ys)):
        st = method_style(k)
        ax.annotate("", xy=(x, y), xycoords="data", xytext=(1.02, yl), textcoords="axes fraction",
                    arrowprops={"arrowstyle": "-", "lw": 0.4, "color": "0.6",
                                "shrinkA": 0, "shrinkB": 2})
        ax.plot([1.05], [yl], transform=ax.transAxes, clip_on=False, ms=3, lw=0,
                marker=st["marker"], color=st["color"], markerfacecolor=st["markerfacecolor"])
        ax.text(1.08, yl, text, transform=ax.transAxes, fontsize=5.5, va="center")


def work_precision_panel(ax, rows, case, methods, floor, reference=None):
    lines = {}
    everything = []
    for k, m in enumerate(methods):
        pts = [(r["wall_seconds"], max(r["error"], floor)) for r in converged(rows, case)
               if r["solver"] == m and r["wall_seconds"] > 0]
        if not pts:
            continue
        everything += pts
        st = method_style(k)
        ax.loglog([t for t, _ in pts], [e for _, e in pts], lw=0, ms=2, alpha=0.45,
                  marker=st["marker"], color=st["color"], markerfacecolor="none")
        front = pareto(pts)
        (lines[m],) = ax.loglog([t for t, _ in front], [e for _, e in front], ms=3.2, lw=0.9,
                                label=m, **st)
    ref_h = None
    if reference and case in reference[1]:
        pts = sorted(reference[1][case])
        everything += pts
        (ref_h,) = ax.loglog([t for t, _ in pts], [e for _, e in pts], "k*-", ms=6, lw=1.0,
                             label=f"{reference[0]} (reference)")
    ax.set_ylim(*log_limits([e for _, e in everything], floor))
    if everything:
        ts = [t for t, _ in everything]
        ax.set_xlim(min(ts) / 1.6, max(ts) * 1.6)
    log_axis(ax.yaxis)
    log_axis(ax.xaxis, 6)
    floor_h = floor_line(ax, floor)
    ax.set_title(case)
    ax.set_xlabel("solve time [s] (median of repetitions)")
    ax.set_ylabel("error (relative)")
    ax.grid(True, which="major", lw=0.3)
    return lines, floor_h, ref_h


def grid(n):
    """(rows, columns, width [in]) of a figure of n panels."""
    if n == 1:
        return 1, 1, SINGLE
    cols = 2 if n in (2, 4) else 3
    return math.ceil(n / cols), cols, DOUBLE


def legend_below(fig, handles, n_rows):
    labels = [h.get_label() for h in handles]
    wide = fig.get_figwidth() > SINGLE + 0.1
    ncol = min(len(handles), 3 if wide else 2) or 1
    rows_of_legend = math.ceil(len(handles) / ncol)
    room = (0.06 + 0.12 * rows_of_legend) / fig.get_figheight()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    fig.tight_layout(rect=(0, room, 1, 1), w_pad=2.0, h_pad=0.8)


def panel_figure(rows, summary, cases, methods, kind, title, reference=None, decorate=None,
                 titles=None):
    """One panel per case (convergence or work_precision), a shared legend below the panels.
    decorate(ax, case) may draw more on a panel and return a handle for the legend."""
    n_rows, n_cols, width = grid(len(cases))
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(width, 2.05 * n_rows + 0.5), squeeze=False)
    handles = {}
    for ax, c in zip(axes.flat, cases):
        if kind == "convergence":
            lines, floor_h = convergence_panel(ax, summary, rows, c, methods)
        else:
            lines, floor_h, ref_h = work_precision_panel(ax, rows, c, methods, summary.floor,
                                                         reference)
            if ref_h is not None:
                handles.setdefault("ref", ref_h)
        for m, h in lines.items():
            handles.setdefault(m, h)
        handles.setdefault("floor", floor_h)
        if decorate is not None:
            handles.setdefault("extra", decorate(ax, c))
        if titles:
            ax.set_title(titles.get(c, c))
    for ax in list(axes.flat)[len(cases):]:
        ax.axis("off")
    order = [m for m in methods if m in handles] + [k for k in ("extra", "ref", "floor")
                                                    if k in handles]
    if title:
        fig.suptitle(title, fontsize=8)
    legend_below(fig, [handles[k] for k in order], n_rows)
    return fig


RACE_CASES = ["curved-cantilever-45-600-ks", "pure-bending-72", "elastica-60", "two-link-pivot"]
RACE_TITLES = {"curved-cantilever-45-600-ks": "45° arc, tip force 600",
               "pure-bending-72": "72° roll-up, end moment",
               "elastica-60": "elastica, tip rotation 60°",
               "two-link-pivot": "two links on a pivot (two_link_pivot.yaml)"}


def read_reference(path):
    with open(path) as f:
        j = json.load(f)
    return j["name"], {c: [(p["seconds"], p["error"]) for p in pts] for c, pts in j["cases"].items()}


def race_figure(rows, summary, reference, folder, written):
    """The work-precision race (bench/harness/race.h): the four race cases, the overall front."""
    cases = [c for c in RACE_CASES if any(r["case"] == c for r in rows)]
    if not cases:
        return
    methods = list(dict.fromkeys(r["solver"] for r in rows if r["case"] in cases))

    def overall_front(ax, c):
        front = pareto([(r["wall_seconds"], max(r["error"], summary.floor))
                        for r in converged(rows, c)
                        if r["wall_seconds"] > 0])
        (h,) = ax.loglog([t for t, _ in front], [e for _, e in front], color="0.82", lw=4,
                         zorder=0, solid_capstyle="round", label="jointbench Pareto front")
        return h

    save(panel_figure(rows, summary, cases, methods, "work_precision", None, reference,
                      overall_front, RACE_TITLES), folder, "race", written)


def result_tasks(rows, reference):
    """The figures of runs.csv as (name, cases, kind, title, race) units of work."""
    cases = list(dict.fromkeys(r["case"] for r in rows))
    tasks = []
    for c in cases:
        if converged(rows, c):
            tasks += [(f"{kind}_{c}", [c], kind, None, False)
                      for kind in ("convergence", "work_precision")]
    for fam in [f for f, _ in FAMILIES] + ["other"]:
        members = [c for c in cases if family(c) == fam and converged(rows, c)]
        if members:
            tasks += [(f"{kind}_{fam}", members, kind, f"{fam} cases: {what}", False)
                      for kind, what in (("convergence", "convergence in N"),
                                         ("work_precision", "work-precision"))]
    if reference:
        tasks.append(("race", [], "work_precision", None, True))
    return tasks


_SHARED = {}  # rows, summary, reference, folder, binary: set before the pool forks, read by workers


def run_task(task):
    """One figure (a unit of work of the pool): returns the files written."""
    rows, summary = _SHARED["rows"], _SHARED["summary"]
    reference, folder = _SHARED["reference"], _SHARED["folder"]
    written = []
    if task[0] == "scene":
        import scene_figures
        return scene_figures.one_figure(_SHARED["binary"], folder, task[1])
    name, cases, kind, title, race = task
    methods = list(dict.fromkeys(r["solver"] for r in rows))
    if race:
        race_figure(rows, summary, reference, folder, written)
    else:
        save(panel_figure(rows, summary, cases, methods, kind, title, reference), folder, name,
             written)
    return written


def draw_all(tasks, jobs):
    if jobs <= 1 or len(tasks) <= 1:
        return [f for t in tasks for f in run_task(t)]
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        return [f for files in pool.imap_unordered(run_task, tasks) for f in files]


def parse_args(argv):
    usage = __doc__
    opts = {"reference": None, "binary": None, "scenes": True}
    args, rest = list(argv[1:]), []
    while args:
        a = args.pop(0)
        if a in ("--reference", "--binary"):
            if not args:
                raise SystemExit(usage)
            opts[a[2:]] = args.pop(0)
        elif a == "--no-scenes":
            opts["scenes"] = False
        elif a.startswith("--"):
            raise SystemExit(f"figures.py: unknown option {a}\n{usage}")
        else:
            rest.append(a)
    if len(rest) != 1:
        raise SystemExit(usage)
    opts["folder"] = rest[0]
    return opts


def main(argv):
    try:
        opts = parse_args(argv)
    except SystemExit as e:
        sys.stderr.write(str(e))
        return 2
    reference = None
    if opts["reference"]:
        try:
            reference = read_reference(opts["reference"])
        except (OSError, KeyError, ValueError) as e:
            sys.stderr.write(f"{opts['reference']}:0: cannot be read as reference points "
                             f"({{\"name\", \"cases\": {{CASE: [{{\"error\", \"seconds\"}}]}}}}): {e}\n")
            return 2
    folder = opts["folder"]
    try:
        rows = read_rows(folder)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write(f"{folder}/runs.csv:0: cannot be read as a jointbench runs.csv: {e}\n")
        return 2
    try:
        summary = read_summary(folder, rows)
    except SummaryError as e:
        sys.stderr.write(f"figures.py: {e}\n")
        return 2
    os.makedirs(os.path.join(folder, "figures"), exist_ok=True)
    os.makedirs(os.path.join(folder, "tables"), exist_ok=True)
    cases = list(dict.fromkeys(r["case"] for r in rows))
    methods = list(dict.fromkeys(r["solver"] for r in rows))
    tabs = tables.write_tables(rows, summary, cases, methods, folder)
    tasks = result_tasks(rows, reference)
    _SHARED.update(rows=rows, summary=summary, reference=reference, folder=folder, binary=None)
    if opts["scenes"]:
        import scene_figures
        binary = opts["binary"] or os.environ.get("JB_BINARY") or \
            os.path.join(ROOT, "build", "jointbench")
        _SHARED["binary"] = os.path.abspath(binary)
        tasks = [("scene", i) for i in range(len(scene_figures.FIGURES))] + tasks
    try:
        written = draw_all(tasks, min(JOBS, os.cpu_count() or 1))
    except Exception as e:  # scene_figures.BinaryError, re-raised from a worker
        if type(e).__name__ != "BinaryError":
            raise
        sys.stderr.write(f"figures.py: {e}\n")
        return 2
    print(f"{len(rows)} runs -> {folder}/figures ({len(written)} files), "
          f"{folder}/tables ({len(tabs)} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
