# SPDX-License-Identifier: MIT
"""Tables of a results folder, each built once as a Table and written as LaTeX (booktabs) and
Markdown from the same formatted cells, so that both files show the same numbers.

    DIR/tables/accuracy.tex|md   per case, N and method the converged error at the tightest
                                 converged tolerance (the meshes of the observed orders)
    DIR/tables/orders.tex|md     observed order per case and method ("exact" when every mesh
                                 is at the rounding floor)
    DIR/tables/cheapest.tex|md   per case and accuracy level the converged run of least median
                                 time
    DIR/tables/fastest.tex|md    the same at the loosest level alone (the file of earlier
                                 versions)
    DIR/tables/timings.tex|md    per case and method, the run at the largest N at the tightest
                                 converged tolerance: median, min and max of the repetitions
The numbers of accuracy, orders, cheapest and fastest, and the floor and levels, are those of
DIR/summary.json (bench/harness/summary.h): only formatted here. Timings are runs.csv's rows.
Times are in milliseconds; errors are the case's own relative measure (`jointbench cases`).
"""
import os

from results import converged

NONE = "--"


class Table:
    """A name (the file stem), a caption, column names and rows of formatted cells."""

    def __init__(self, name, caption, columns, align):
        self.name, self.caption, self.columns, self.align = name, caption, columns, align
        self.rows = []

    def add(self, cells):
        assert len(cells) == len(self.columns), (cells, self.columns)
        self.rows.append([str(c) for c in cells])

    def latex(self):
        def esc(s):
            return s.replace("\\", r"\textbackslash{}").replace("_", r"\_").replace(
                "%", r"\%").replace("&", r"\&").replace("#", r"\#").replace("<=", r"$\le$")

        lines = [f"% {self.caption}", r"\begin{tabular}{" + self.align + "}", r"\toprule",
                 " & ".join(esc(c) for c in self.columns) + r" \\", r"\midrule"]
        lines += [" & ".join(esc(c) for c in r) + r" \\" for r in self.rows]
        lines += [r"\bottomrule", r"\end{tabular}", ""]
        return "\n".join(lines)

    def markdown(self):
        def esc(s):
            return s.replace("|", r"\|")

        lines = [f"{self.caption}", "", "| " + " | ".join(esc(c) for c in self.columns) + " |",
                 "|" + "|".join("---" if a == "l" else "--:" for a in self.align) + "|"]
        lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in self.rows]
        return "\n".join(lines) + "\n"


def fmt_error(e):
    return f"{e:.2e}"


def fmt_ms(seconds):
    return f"{1e3 * seconds:.3g}"


def fmt_tol(t):
    return f"{t:.0e}"


def accuracy_table(summary, cases, methods):
    t = Table("accuracy", "Converged error per case, elements per beam N and method at the "
              "tightest converged tolerance (the case's relative error measure).",
              ["case", "N"] + methods, "lr" + "r" * len(methods))
    for c in cases:
        per = {}
        for m in methods:
            o = summary.order(c, m)
            per[m] = {p["elements"]: p for p in o["points"]} if o else {}
        for n in sorted({n for m in methods for n in per[m]}):
            t.add([c, n] + [fmt_error(per[m][n]["error"]) if n in per[m] else NONE
                            for m in methods])
    return t


def order_cell(entry):
    if entry is None:
        return NONE
    if entry["status"] == "exact":
        return "exact"
    return NONE if entry["order"] is None else f"{entry['order']:.2f}"


def orders_table(summary, cases, methods):
    t = Table("orders", "Observed order of convergence in N per case and method (least squares "
              "on log-log over the meshes above the rounding floor "
              f"{summary.floor:.0e}).", ["case"] + methods, "l" + "r" * len(methods))
    for c in cases:
        t.add([c] + [order_cell(summary.order(c, m)) for m in methods])
    return t


def cheapest_table(summary, cases, levels=None, name="cheapest"):
    """levels: a leading part of summary.levels (all of them by default)."""
    t = Table(name, "Cheapest converged method per case and error level (median solve time "
              "of the repetitions).", ["case", "error <=", "method", "N", "tolerance",
                                       "time [ms]"], "lrlrrr")
    for c in cases:
        for k, (level, b) in enumerate(summary.cheapest(c)):
            if levels is not None and k >= len(levels):
                break
            if b is None:  # one row saying so, at the first level; none for the tighter ones
                if k == 0:
                    t.add([c, fmt_tol(level), NONE, NONE, NONE, NONE])
                break
            t.add([c, fmt_tol(level), b["method"], b["elements"], fmt_tol(b["tolerance"]),
                   fmt_ms(b["wall_seconds"])])
    return t


def timing_run(rows, case, method):
    ok = [r for r in converged(rows, case) if r["solver"] == method]
    if not ok:
        return None
    n = max(r["elements"] for r in ok)
    return min((r for r in ok if r["elements"] == n), key=lambda r: r["tolerance"])


def timings_table(rows, cases, methods):
    t = Table("timings", "Solve time per case and method at the largest N, tightest converged "
              "tolerance: median, minimum and maximum over the repetitions.",
              ["case", "method", "N", "tolerance", "median [ms]", "min [ms]", "max [ms]",
               "repetitions"], "llrrrrrr")
    for c in cases:
        for m in methods:
            r = timing_run(rows, c, m)
            if r is not None:
                t.add([c, m, r["elements"], fmt_tol(r["tolerance"]), fmt_ms(r["wall_seconds"]),
                       fmt_ms(r["wall_seconds_min"]), fmt_ms(r["wall_seconds_max"]),
                       r["repetitions"]])
    return t


def all_tables(rows, summary, cases, methods):
    return [accuracy_table(summary, cases, methods), orders_table(summary, cases, methods),
            cheapest_table(summary, cases),
            cheapest_table(summary, cases, summary.levels[:1], "fastest"),
            timings_table(rows, cases, methods)]


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_tables(rows, summary, cases, methods, folder):
    """Every table as DIR/tables/NAME.tex and NAME.md; returns the file names written."""
    written = []
    for t in all_tables(rows, summary, cases, methods):
        for ext, text in (("tex", t.latex()), ("md", t.markdown())):
            write_atomically(os.path.join(folder, "tables", f"{t.name}.{ext}"), text)
            written.append(f"{t.name}.{ext}")
    return written
