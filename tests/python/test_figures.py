# SPDX-License-Identifier: MIT
"""paper/: the figures program, its tables, plot_shape.py and the paper skeleton.

Run by ctest (test `python.module`, with JB_BINARY set) or by hand:
  PYTHONPATH=build/python JB_BINARY=build/jointbench /usr/bin/python3 -m pytest -q tests/python/test_figures.py
  * paper/figures.py on tests/fixtures/results-small (60 rows of `jointbench run --quick` and
    their summary.json, which the C++ test Summary.CommittedFixtureIsTheSummaryOfItsRuns keeps
    equal to the summary of the runs.csv) writes every expected figure (PDF and PNG) and table
    (LaTeX and Markdown), nothing half-written;
  * the Markdown and LaTeX tables hold the same cells; every number of the accuracy, orders,
    cheapest and fastest tables is summary.json's, and the timings are the CSV's; the orders
    and cheapest runs also equal a fit and a search of the CSV done here, and the midpoint
    cases show their order 2;
  * a folder without summary.json, or with one of fewer rows than runs.csv, is refused with
    the command that regenerates it, and that command makes the folder drawable;
  * plot_shape.py draws a real solution as a PNG, with and without a reference; it says
    python3-matplotlib when matplotlib cannot be imported;
  * paper/jointbench.tex builds with latexmk over the results (skipped without latexmk).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
PYTHON = "/usr/bin/python3"
PAPER = os.path.join(ROOT, "paper")
FIXTURE_DIR = os.path.join(ROOT, "tests", "fixtures", "results-small")
FIXTURE = os.path.join(FIXTURE_DIR, "runs.csv")
SUMMARY = os.path.join(FIXTURE_DIR, "summary.json")
CASES = ["pure-bending-quarter", "euler-column", "rigid-links-pivot-cosine",
         "prismatic-stop-active"]
FAMILIES = ["bending", "buckling", "jointed"]  # of the fixture's cases (results.FAMILIES)
SCENE_FIGURES = ["shapes_rollup", "shapes_elastica", "shapes_joints", "shapes_3d",
                 "load_deflection_column", "load_deflection_cantilever", "solver_histories"]
FIGURES = ([f"{k}_{c}" for k in ("convergence", "work_precision") for c in CASES]
           + [f"{k}_{f}" for k in ("convergence", "work_precision") for f in FAMILIES]
           + SCENE_FIGURES)
TABLES = ["accuracy", "orders", "cheapest", "fastest", "timings"]

sys.path.insert(0, PAPER)


def fixture_rows():
    with open(FIXTURE, newline="") as f:
        return list(csv.DictReader(f))


def fixture_summary():
    with open(SUMMARY) as f:
        return json.load(f)


def summary_order(summary, case, method):
    c = next(c for c in summary["cases"] if c["case"] == case)
    return next((o for o in c["orders"] if o["method"] == method), None)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """The fixture's runs.csv and summary.json in a fresh folder, through
    `paper/figures.py DIR --binary`."""
    out = tmp_path_factory.mktemp("results-small")
    shutil.copy(FIXTURE, out / "runs.csv")
    shutil.copy(SUMMARY, out / "summary.json")
    p = subprocess.run([PYTHON, os.path.join(PAPER, "figures.py"), str(out), "--binary", BINARY],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return out


def test_every_figure_and_table_is_written(results):
    figures = sorted(os.listdir(results / "figures"))
    expected = sorted(f"{n}.{e}" for n in FIGURES for e in ("pdf", "png"))
    assert figures == expected  # exactly these: no leftover .tmp, nothing missing or extra
    for name in figures:
        with open(results / "figures" / name, "rb") as f:
            head = f.read(8)
        assert head.startswith(b"%PDF" if name.endswith(".pdf") else b"\x89PNG"), name
    assert sorted(os.listdir(results / "tables")) == sorted(
        f"{t}.{e}" for t in TABLES for e in ("tex", "md"))


def test_pdf_fonts_are_truetype(results):
    with open(results / "figures" / "convergence_jointed.pdf", "rb") as f:
        pdf = f.read()
    assert b"/TrueType" in pdf or b"/CIDFontType2" in pdf
    assert b"/Type3" not in pdf


def test_png_is_300_dpi_and_column_wide(results):
    with open(results / "figures" / "convergence_pure-bending-quarter.png", "rb") as f:
        data = f.read()
    width = int.from_bytes(data[16:20], "big")
    assert 3.0 * 300 <= width <= 3.9 * 300  # single column, 3.5 in (+ the tight bounding box)
    with open(results / "figures" / "convergence_jointed.png", "rb") as f:
        data = f.read()
    assert 6.5 * 300 <= int.from_bytes(data[16:20], "big") <= 7.6 * 300  # double column


def markdown_cells(path):
    lines = [ln for ln in open(path).read().splitlines() if ln.startswith("|")]
    rows = [[c.strip() for c in ln.strip("|").split(" | ")] for ln in lines]
    return rows[0], rows[2:]  # the header, the body (after the |---| line)


def latex_cells(path):
    text = open(path).read()
    body = text.split(r"\midrule")[1].split(r"\bottomrule")[0]
    header = text.split(r"\toprule")[1].split(r"\midrule")[0]

    def cells(line):
        line = line.strip().rstrip("\\").strip()
        return [c.strip().replace(r"\_", "_").replace(r"$\le$", "<=") for c in line.split(" & ")]

    return cells(header), [cells(ln) for ln in body.strip().splitlines()]


@pytest.mark.parametrize("table", TABLES)
def test_markdown_and_latex_hold_the_same_cells(results, table):
    md = markdown_cells(results / "tables" / f"{table}.md")
    tex = latex_cells(results / "tables" / f"{table}.tex")
    assert md == tex
    assert md[1], f"{table}: no rows"


def close(cell, value, digits=3):
    return cell != "--" and math.isclose(float(cell), value, rel_tol=0.6 * 10 ** (1 - digits))


def table_cells(results, table, fmt):
    path = results / "tables" / f"{table}.{fmt}"
    return markdown_cells(path) if fmt == "md" else latex_cells(path)


@pytest.mark.parametrize("fmt", ["md", "tex"])
def test_accuracy_table_equals_the_summary(results, fmt):
    header, body = table_cells(results, "accuracy", fmt)
    summary = fixture_summary()
    methods = header[2:]
    assert methods == summary["methods"]
    points = {(c["case"], o["method"], p["elements"]): p["error"]
              for c in summary["cases"] for o in c["orders"] for p in o["points"]}
    seen = set()
    for row in body:
        case, n = row[0], int(row[1])
        for m, cell in zip(methods, row[2:]):
            if (case, m, n) in points:
                assert close(cell, points[(case, m, n)]), (case, m, n, cell)
                seen.add((case, m, n))
            else:
                assert cell == "--", (case, m, n, cell)
    assert seen == set(points)


@pytest.mark.parametrize("fmt", ["md", "tex"])
def test_orders_table_equals_the_summary(results, fmt):
    header, body = table_cells(results, "orders", fmt)
    summary = fixture_summary()
    assert header[1:] == summary["methods"]
    assert [r[0] for r in body] == [c["case"] for c in summary["cases"]]
    for row in body:
        for m, cell in zip(header[1:], row[1:]):
            o = summary_order(summary, row[0], m)
            if o is not None and o["status"] == "exact":
                assert cell == "exact", (row[0], m)
            elif o is None or o["order"] is None:
                assert cell == "--", (row[0], m)
            else:
                assert abs(float(cell) - o["order"]) <= 0.005 + 1e-12, (row[0], m, cell)
    floor = f"{summary['error_floor']:.0e}"
    assert floor in open(results / "tables" / f"orders.{fmt}").read()


def test_orders_equal_a_fit_of_the_csv_and_the_midpoint_order():
    """summary.json's orders against a least-squares fit done here on the CSV (one tolerance
    per mesh in the fixture), and against the order 2 of the midpoint rule."""
    summary = fixture_summary()
    floor = summary["error_floor"]
    assert floor == 1e-12
    best = {}
    for r in fixture_rows():
        if r["status"] == "converged" and math.isfinite(float(r["error"])):
            best.setdefault((r["case"], r["solver"]), []).append(
                (int(r["elements"]), float(r["error"])))
    for (case, method), pts in best.items():
        o = summary_order(summary, case, method)
        above = [(math.log(n), math.log(e)) for n, e in pts if e > floor]
        if not above:
            assert o["status"] == "exact", (case, method)
        elif len(above) < 2:
            assert o["status"] == "too_few_points", (case, method)
        else:
            mx = sum(x for x, _ in above) / len(above)
            my = sum(y for _, y in above) / len(above)
            slope = (sum((x - mx) * (y - my) for x, y in above)
                     / sum((x - mx) ** 2 for x, _ in above))
            assert o["order"] == pytest.approx(-slope, rel=1e-9), (case, method)
    for c in summary["cases"]:
        if c["expected_order"] == 2:
            for o in c["orders"]:
                assert o["order"] == pytest.approx(2.0, abs=0.05), (c["case"], o["method"])


def test_timings_table_equals_the_csv(results):
    header, body = latex_cells(results / "tables" / "timings.tex")
    assert header[4:7] == ["median [ms]", "min [ms]", "max [ms]"]
    rows = fixture_rows()
    assert len(body) == len({(r["case"], r["solver"]) for r in rows})
    for case, method, n, tol, med, lo, hi, reps in body:
        r = [r for r in rows if (r["case"], r["solver"], r["elements"]) == (case, method, n)
             and math.isclose(float(r["tolerance"]), float(tol), rel_tol=0.1)]
        assert len(r) == 1, (case, method, n, tol)
        for cell, key in ((med, "wall_seconds"), (lo, "wall_seconds_min"),
                          (hi, "wall_seconds_max")):
            assert close(cell, 1e3 * float(r[0][key])), (case, method, key)
        assert int(reps) == int(r[0]["repetitions"])


def expected_cheapest_rows(summary, levels):
    """The rows of the cheapest table: per case its levels up to the first that no run reaches
    (that one shown as "--" only when it is the first)."""
    out = []
    for c in summary["cases"]:
        for k, e in enumerate(c["cheapest"][:levels]):
            if e["run"] is None:
                if k == 0:
                    out.append((c["case"], e["level"], None))
                break
            out.append((c["case"], e["level"], e["run"]))
    return out


@pytest.mark.parametrize("fmt", ["md", "tex"])
@pytest.mark.parametrize("table", ["cheapest", "fastest"])
def test_cheapest_tables_equal_the_summary(results, table, fmt):
    header, body = table_cells(results, table, fmt)
    summary = fixture_summary()
    expected = expected_cheapest_rows(summary, None if table == "cheapest" else 1)
    assert len(body) == len(expected)
    assert body
    for (case, level, method, n, tol, ms), (c, lv, run) in zip(body, expected):
        assert case == c
        assert float(level) == lv
        if run is None:
            assert [method, n, tol, ms] == ["--"] * 4
            continue
        assert (method, int(n)) == (run["method"], run["elements"])
        assert close(tol, run["tolerance"], 1)
        assert close(ms, 1e3 * run["wall_seconds"])


def test_cheapest_table_is_the_least_time_at_each_level(results):
    """The same table against a search of the CSV done here."""
    header, body = markdown_cells(results / "tables" / "cheapest.md")
    rows = [r for r in fixture_rows() if r["status"] == "converged"]
    assert body
    for case, level, method, n, tol, ms in body:
        ok = [r for r in rows if r["case"] == case and float(r["error"]) <= float(level)]
        if method == "--":
            assert not ok
            continue
        fastest = min(ok, key=lambda r: float(r["wall_seconds"]))
        assert (method, n) == (fastest["solver"], fastest["elements"])
        assert close(ms, 1e3 * float(fastest["wall_seconds"]))


def figures(folder):
    return subprocess.run([PYTHON, os.path.join(PAPER, "figures.py"), str(folder), "--no-scenes"],
                          capture_output=True, text=True, timeout=300)


def test_a_folder_without_summary_json_names_the_command(tmp_path):
    shutil.copy(FIXTURE, tmp_path / "runs.csv")
    p = figures(tmp_path)
    assert p.returncode == 2
    assert f"jointbench summary {tmp_path}" in p.stderr, p.stderr
    assert not os.path.exists(tmp_path / "tables")  # nothing computed in its place
    s = subprocess.run([BINARY, "summary", str(tmp_path)], capture_output=True, text=True)
    assert s.returncode == 0, s.stderr
    with open(tmp_path / "summary.json") as f:
        assert json.load(f) == fixture_summary()
    assert figures(tmp_path).returncode == 0


def test_a_summary_of_other_rows_is_refused(tmp_path):
    lines = open(FIXTURE).read().splitlines(keepends=True)
    with open(tmp_path / "runs.csv", "w") as f:
        f.writelines(lines[:-1])  # a row fewer than the summary's
    shutil.copy(SUMMARY, tmp_path / "summary.json")
    p = figures(tmp_path)
    assert p.returncode == 2
    assert "summary.json" in p.stderr and f"jointbench summary {tmp_path}" in p.stderr, p.stderr


def test_families_from_the_prefix_table():
    import results as r
    assert [r.family(c) for c in ("pure-bending-72", "cantilever-tip-load-5",
                                  "curved-cantilever-45-600-ks", "two-link-pivot",
                                  "rigid-links-pivot-linear", "pivot-spring-end-moment",
                                  "prismatic-stop-active", "cylindrical-joint", "euler-column",
                                  "spring-hinged-column", "elastica-150", "no-such-case")] == \
        ["bending"] * 3 + ["jointed"] * 5 + ["buckling"] * 2 + ["elastica", "other"]


def test_elastica_closed_forms():
    import analytic
    assert analytic.ellipk(math.sin(math.pi / 4)) == pytest.approx(1.854074677301372, rel=1e-14)
    p, d, _ = analytic.column_postbuckling(math.radians(1e-4))
    assert p == pytest.approx(1.0, abs=1e-10) and d == pytest.approx(0.0, abs=1e-5)
    t0, d, x = analytic.cantilever_tip_load(1.0)  # Bisshopp and Drucker (1945)
    assert (t0, d, x) == pytest.approx((0.4613519, 0.3017207, 0.9435667), abs=2e-7)


def solve(tmp_path, name, *args):
    out = tmp_path / name
    p = subprocess.run([BINARY, "solve", os.path.join(ROOT, "data", "scenes", "cylindrical.yaml"),
                        "--solver", "newton-rtr", "--json", str(out), *args],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


def test_plot_shape_draws_a_solution(tmp_path):
    sol = solve(tmp_path, "solution.json")
    ref = solve(tmp_path, "reference.json", "--load-factor", "0")
    for reference, out in ((str(ref), tmp_path / "shape.png"), ("-", tmp_path / "bare.png")):
        p = subprocess.run([PYTHON, os.path.join(PAPER, "plot_shape.py"), str(sol), reference,
                            str(out)], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        with open(out, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
        assert not os.path.exists(str(out) + ".tmp")
    p = subprocess.run([PYTHON, os.path.join(PAPER, "plot_shape.py"), str(tmp_path / "none.json"),
                        "-", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert p.returncode == 2 and "none.json" in p.stderr
    assert not os.path.exists(tmp_path / "x.png")


def test_solve_plot(tmp_path):
    """`jointbench solve --plot` draws through plot_shape.py, PNG and PDF; a bad path is exit 2."""
    scene = os.path.join(ROOT, "data", "scenes", "cylindrical.yaml")
    for name, magic in (("s.png", b"\x89PNG"), ("s.pdf", b"%PDF")):
        out = tmp_path / name
        p = subprocess.run([BINARY, "solve", scene, "--solver", "newton-rtr", "--plot", str(out)],
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        assert out.read_bytes()[:len(magic)] == magic
    p = subprocess.run([BINARY, "solve", scene, "--plot", str(tmp_path / "no" / "dir" / "s.png")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--plot" in p.stderr


@pytest.mark.parametrize("script", ["plot_shape.py", "figures.py"])
def test_a_missing_matplotlib_is_named(tmp_path, script):
    # -S: no site-packages, so neither matplotlib nor numpy can be imported
    p = subprocess.run([PYTHON, "-S", os.path.join(PAPER, script), str(tmp_path / "a.json"), "-",
                        str(tmp_path / "a.png")] if script == "plot_shape.py" else
                       [PYTHON, "-S", os.path.join(PAPER, script), str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "python3-matplotlib" in p.stderr


def test_paper_builds_with_latexmk(results, tmp_path):
    if shutil.which("latexmk") is None or shutil.which("pdflatex") is None:
        pytest.skip("latexmk or pdflatex not on PATH (optional: apt-get install latexmk "
                    "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended)")
    out = tmp_path / "paper"
    p = subprocess.run(["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error",
                        f"-outdir={out}", f"-usepretex=\\def\\resultsdir{{{results}}}",
                        "jointbench.tex"], cwd=PAPER, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stdout[-3000:]
    log = open(out / "jointbench.log", errors="replace").read().replace("\n", "")  # unwrap
    included = [f"{k}_{f}" for k in ("convergence", "work_precision") for f in FAMILIES]
    for name in included + SCENE_FIGURES:
        assert f"figures/{name}.pdf" in log, name
    for name in ("orders", "accuracy", "cheapest", "timings"):
        assert f"tables/{name}.tex" in log, name
    with open(out / "jointbench.pdf", "rb") as f:
        assert f.read(4) == b"%PDF"
