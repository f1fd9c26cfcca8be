# SPDX-License-Identifier: MIT
"""The Python module (docs/python.md, bench/python/module.cc) against the command line.

Run by ctest (test `python.module`) with PYTHONPATH=build/python and JB_BINARY set:
  * solve: the result equals `jointbench solve --json` key for key (times excepted), for two
    solvers, and tip_position / nodes agree with that JSON;
  * bad scenes raise SceneError with the command line's FILE:LINE: key message; bad options
    raise ValueError with the command line's message; unknown keywords TypeError;
  * scenes are immutable; the GIL is released during a solve (another thread runs Python code
    while it runs, counted by events); SIGINT interrupts a running solve with KeyboardInterrupt;
  * critical equals pi^2/4 for the Euler column (closed form), path equals `path --csv`,
    run_suite(quick=True) equals `run --quick` in every accuracy column;
  * paper/pivot_sweep.py runs and writes its figure;
  * every solver option of solver_options() is a keyword of solve, critical and path, a bad
    value or another solver's option raises ValueError with the command line's message, and a
    scene's options solve as the command line solves them.
"""
import csv
import json
import math
import os
import select
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import jointbench

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
TWO_LINK = os.path.join(ROOT, "data", "scenes", "two_link_pivot.yaml")
COLUMN = os.path.join(ROOT, "data", "scenes", "euler_column.yaml")
SLENDER = os.path.join(ROOT, "data", "extremes", "slender-1e10.yaml")
TIMES = {"wall_seconds", "cpu_seconds", "setup_seconds", "date"}  # measured or stamped per run


def cli(*args, check=True):
    p = subprocess.run([BINARY, *args], capture_output=True, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"jointbench {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


def assert_same(a, b, where="$"):
    """Equal key for key; floats to 1e-12 relative (the same code on the same input)."""
    if isinstance(a, dict):
        assert isinstance(b, dict), where
        assert sorted(a) == sorted(b), f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            if k not in TIMES:
                assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-300), where
    else:
        assert a == b, where


def test_lists():
    assert {"newton-rtr", "ceres-energy", "ceres-equilibrium", "gradient-flow-l2",
            "gradient-flow-h1"} <= set(jointbench.solvers())
    assert cli("solvers").stdout.count("\n    default caps") == len(jointbench.solvers())
    names = jointbench.cases()
    assert "two-link-pivot" in names
    assert len(names) == cli("cases").stdout.count("\n    error: ")



def test_version_is_the_binarys():
    """__version__ and __revision__ are those `jointbench --version` prints (build_info.h)."""
    p = cli("--version")
    assert p.returncode == 0, p.stderr
    words = p.stdout.split()
    assert words[0] == "jointbench" and words[1] == jointbench.__version__
    assert f"(revision {jointbench.__revision__}," in p.stdout
    assert len(jointbench.__version__.split(".")) == 3


def _stub():
    import ast
    path = os.path.join(ROOT, "bench", "python", "jointbench.pyi")
    return ast.parse(open(path).read())


def _params(doc_first_line):
    """Parameter names of a pybind11 signature line 'f(a: T, b: U = d, **kwargs) -> R'."""
    inside = doc_first_line[doc_first_line.index("(") + 1:doc_first_line.rindex(") ->")]
    names, depth, cur = [], 0, ""
    for ch in inside + ",":
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        if ch == "," and depth == 0:
            if cur.strip():
                names.append(cur.strip().split(":")[0].split("=")[0].strip())
            cur = ""
        else:
            cur += ch
    return [n.replace("**kwargs", "**") for n in names if n != "self"]


def test_stub_declares_what_the_module_has():
    """bench/python/jointbench.pyi (installed beside the module) names every public function,
    class and member of the module with the same parameters, and nothing else."""
    import ast
    tree = _stub()
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    public = {n for n in dir(jointbench) if not n.startswith("_")}
    assert public == set(funcs) | set(classes)
    for name, node in funcs.items():
        stub = [a.arg for a in node.args.args] + (["**"] if node.args.kwarg else [])
        assert stub == _params(getattr(jointbench, name).__doc__.split("\n")[0]), name
        assert ast.get_docstring(node), f"{name} has no docstring in the stub"
    for cls in ("Scene", "Result"):
        members = {n.name for n in classes[cls].body if isinstance(n, ast.FunctionDef)}
        actual = {n for n in vars(getattr(jointbench, cls)) if not n.startswith("_")}
        assert members == actual, cls
    for name in ("__version__", "__revision__"):
        assert any(isinstance(n, ast.AnnAssign) and n.target.id == name for n in tree.body)
    assert os.path.exists(os.path.join(os.path.dirname(jointbench.__file__), "jointbench.pyi"))

@pytest.mark.parametrize("solver", ["newton-rtr", "ceres-energy"])
def test_solve_equals_command_line_json(tmp_path, solver):
    scene = jointbench.load_scene(TWO_LINK)
    r = jointbench.solve(scene, solver=solver, tolerance=1e-10, elements=16)
    out = tmp_path / "solve.json"
    p = cli("solve", TWO_LINK, "--solver", solver, "--tolerance", "1e-10", "--elements", "16",
            "--json", str(out))
    assert p.returncode == 0, p.stderr
    expected = json.loads(out.read_text())
    d = r.to_dict()
    assert_same(d, expected)
    assert r.converged and r.status == "converged" and r.residual <= 1e-10
    assert r.iterations == expected["solver"]["iterations"] and r.wall_seconds > 0
    tip = r.tip_position(beam=-1)
    assert tip.shape == (3,)
    np.testing.assert_allclose(tip, expected["beams"][-1]["tip"]["position"], rtol=0, atol=1e-14)
    nodes = r.nodes(0)
    assert nodes.shape == (17, 3) and np.isfinite(nodes).all()
    np.testing.assert_allclose(nodes[0], [0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(r.nodes(1)[-1], tip, atol=1e-15)
    d_ = r.directors(1)
    assert d_.shape == (17, 3, 3)
    np.testing.assert_allclose(d_[-1] @ d_[-1].T, np.eye(3), atol=1e-12)


def test_extrapolate_equals_command_line(tmp_path):
    scene = jointbench.load_scene(TWO_LINK)
    r = jointbench.solve(scene, solver="newton-rtr", elements=8, extrapolate=True)
    out = tmp_path / "x.json"
    assert cli("solve", TWO_LINK, "--solver", "newton-rtr", "--elements", "8", "--extrapolate",
               "--json", str(out)).returncode == 0
    assert_same(r.to_dict(), json.loads(out.read_text()))
    assert r.nodes(0).shape == (17, 3)  # the 2N mesh


def test_three_levels_equal_command_line_and_refuse_other_counts(tmp_path):
    scene = jointbench.load_scene(TWO_LINK)
    r = jointbench.solve(scene, solver="newton-rtr", elements=8, extrapolate=3)
    out = tmp_path / "x3.json"
    assert cli("solve", TWO_LINK, "--solver", "newton-rtr", "--elements", "8",
               "--extrapolate-levels", "3", "--json", str(out)).returncode == 0
    assert_same(r.to_dict(), json.loads(out.read_text()))
    assert r.nodes(0).shape == (33, 3)  # the 4N mesh
    assert r.to_dict()["extrapolated"]["levels"] == 3
    two = jointbench.solve(scene, solver="newton-rtr", elements=8, extrapolate=2).to_dict()
    assert two["extrapolated"]["levels"] == 2
    # The three-level estimate (of the two-level value's error) is far below the two-level one.
    assert r.to_dict()["extrapolated"]["error_estimate"] < 0.1 * two["extrapolated"]["error_estimate"]
    for bad in (1, 4, "3", 2**70):
        with pytest.raises(ValueError):
            jointbench.solve(scene, elements=8, extrapolate=bad)
    # numpy's booleans and integers are what they say.
    assert jointbench.solve(scene, elements=8, extrapolate=np.int64(3)).to_dict()[
        "extrapolated"]["levels"] == 3
    assert jointbench.solve(scene, elements=8, extrapolate=np.bool_(True)).to_dict()[
        "extrapolated"]["levels"] == 2
    assert "extrapolated" not in jointbench.solve(scene, elements=8,
                                                  extrapolate=np.bool_(False)).to_dict()


def test_bad_scene_raises_scene_error_with_the_command_line_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(TWO_LINK).read().replace("length: 1.0", "lenght: 1.0", 1))
    with pytest.raises(jointbench.SceneError) as e:
        jointbench.load_scene(str(bad))
    p = cli("solve", str(bad), check=False)
    assert p.returncode == 2
    assert str(e.value) == p.stderr.strip().splitlines()[-1]
    assert str(e.value).startswith(f"{bad}:") and "lenght" in str(e.value)
    assert "length" in str(e.value).replace("lenght", "")  # the nearest valid key
    assert isinstance(e.value, ValueError)
    with pytest.raises(jointbench.SceneError, match="cannot"):
        jointbench.load_scene(str(tmp_path / "missing.yaml"))
    with pytest.raises(jointbench.SceneError, match=r"^<text>:\d+:"):
        jointbench.scene_from_yaml("name: x\nbeams: 3\n", "<text>")


def test_bad_options():
    scene = jointbench.load_scene(TWO_LINK)
    with pytest.raises(ValueError) as e:
        jointbench.solve(scene, solver="nope")
    p = cli("solve", TWO_LINK, "--solver", "nope", check=False)
    assert p.returncode == 2 and str(e.value) == p.stderr.strip().splitlines()[-1]
    with pytest.raises(ValueError, match="trust"):
        jointbench.solve(scene, solver="ceres-energy", trust_region="bogus")
    with pytest.raises(TypeError, match="unexpected keyword argument 'tolerence'"):
        jointbench.solve(scene, tolerence=1e-8)
    with pytest.raises(ValueError, match="elements"):
        jointbench.solve(scene, elements=0)
    with pytest.raises(IndexError):
        jointbench.solve(scene, solver="newton-rtr", elements=4).nodes(2)


def test_scene_is_immutable():
    scene = jointbench.load_scene(TWO_LINK)
    assert scene.name == "two-link-pivot" and scene.beams == ["b1", "b2"]
    assert scene.elements == [32, 32] and scene.num_joints == 1
    with pytest.raises(AttributeError):
        scene.name = "other"
    with pytest.raises(AttributeError):
        scene.beams = []


# The GIL test's child. A worker thread solves with verbose output on fd 2, which is a one-page
# pipe read by the main thread: the solve cannot run more than a page of iteration lines ahead of
# the main thread's reading, so it cannot end (it needs ~1800 iterations, and its cap is 1e5)
# until the main thread, a second Python thread, has read five iteration lines (each read is
# Python code that needs the GIL, counted as an event) and cancelled it with SIGINT. If the solve held the
# GIL, the main thread could not run until the solve had returned: no read while it runs, and
# the solve blocks on the full pipe (the parent's timeout then fails the test: 1 s is usual).
GIL_CHILD = r"""
import fcntl, json, os, signal, sys, threading
import jointbench
scene = jointbench.load_scene(sys.argv[1])
r, w = os.pipe()
fcntl.fcntl(w, fcntl.F_SETPIPE_SZ, 4096)
saved = os.dup(2)
os.dup2(w, 2)
os.close(w)
outcome = {}
def solve():
    try:
        jointbench.solve(scene, solver="ceres-energy", elements=1024, max_iterations=100000,
                         verbose=True)
        outcome["end"] = "returned"
    except KeyboardInterrupt:
        outcome["end"] = "interrupted"
    finally:
        os.dup2(saved, 2)  # closes the pipe's write end: the reader sees its end
worker = threading.Thread(target=solve)
worker.start()
reads, text = 0, b""
while text.count(b"  iteration ") < 5:
    chunk = os.read(r, 4096)
    if not chunk:
        break  # the solve ended by itself
    reads += 1
    text += chunk
in_progress = "end" not in outcome  # read by this thread while the solve runs
os.kill(os.getpid(), signal.SIGINT)  # the solve's handler: a cancel
while os.read(r, 65536):
    pass
worker.join()
print(json.dumps({"reads": reads, "lines": text.count(b"  iteration "),
                  "in_progress": in_progress, "end": outcome.get("end")}))
"""


def test_gil_is_released_during_a_solve():
    try:
        p = subprocess.run([sys.executable, "-c", GIL_CHILD, SLENDER], capture_output=True,
                           text=True, env=dict(os.environ), timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail("no end in 120 s: the solve blocks on its full stderr pipe, whose reader "
                    "thread cannot run: the solve holds the GIL")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    # Five iteration lines read by the other thread while the solve ran, then its cancel ended
    # the solve: both threads ran Python code concurrently with the solve.
    assert d["lines"] >= 5 and d["reads"] >= 1, d
    assert d["in_progress"] and d["end"] == "interrupted", d


def test_sigint_interrupts_a_long_solve():
    # The child solves with verbose output: its first iteration line (on stderr) shows that the
    # solve, and its SIGINT handler, are running. Uninterrupted, it would run to its cap of 1e5
    # iterations (hours); interrupted, it returns at its next iteration.
    code = (
        "import jointbench, sys\n"
        f"s = jointbench.load_scene({SLENDER!r})\n"
        "try:\n"
        "    jointbench.solve(s, solver='ceres-energy', elements=2048, max_iterations=100000,\n"
        "                     verbose=True)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True); sys.exit(7)\n"
        "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=dict(os.environ))
    try:
        # Bounded: the loop ends at the first iteration line, at the child's end (EOF), or at a
        # deadline that only a hung child reaches.
        seen, deadline = b"", time.monotonic() + 240
        while b"  iteration " not in seen:
            left = deadline - time.monotonic()
            assert left > 0, f"no iteration line within 240 s: {seen[-2000:]!r}"
            ready, _, _ = select.select([p.stderr], [], [], left)
            if ready:
                chunk = os.read(p.stderr.fileno(), 65536)
                assert chunk, f"the child ended before iterating: {seen[-2000:]!r}"
                seen += chunk
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=240)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 7, (out, err[-2000:])
    assert b"interrupted" in out


def test_critical_is_euler(tmp_path):
    scene = jointbench.load_scene(COLUMN)
    d = jointbench.critical(scene, elements=32)
    lam = d["critical_load_factor"]
    assert abs(lam - math.pi ** 2 / 4) / (math.pi ** 2 / 4) < 1e-3
    out = tmp_path / "c.json"
    assert cli("critical", COLUMN, "--elements", "32", "--json", str(out)).returncode == 0
    assert lam == pytest.approx(json.loads(out.read_text())["critical_load_factor"], rel=1e-12)


def test_path_equals_command_line_csv(tmp_path):
    scene = jointbench.load_scene(TWO_LINK)
    pts = jointbench.path(scene, to=2.0, steps=4, elements=8, solver="newton-rtr")
    out = tmp_path / "p.csv"
    assert cli("path", TWO_LINK, "--to", "2", "--steps", "4", "--elements", "8", "--solver",
               "newton-rtr", "--csv", str(out)).returncode == 0
    rows = list(csv.DictReader(open(out)))
    assert len(pts) == len(rows) == 4
    for p, row in zip(pts, rows):
        assert sorted(p) == sorted(row)
        assert p["status"] == row["status"] == "converged"
        for k, v in row.items():
            if k != "status":
                assert float(p[k]) == pytest.approx(float(v), rel=1e-12, abs=1e-300), k
    assert [p["lambda"] for p in pts] == pytest.approx([0.5, 1.0, 1.5, 2.0])


def test_run_suite_quick_equals_command_line(tmp_path):
    py_out, cli_out = tmp_path / "py", tmp_path / "cli"
    d = jointbench.run_suite(None, out=str(py_out), quick=True, jobs=1)
    assert cli("run", "--quick", "--out", str(cli_out), "--jobs", "1").returncode == 0
    rows = list(csv.DictReader(open(cli_out / "runs.csv")))
    assert d["executed"] == len(rows) == len(d["rows"]) and d["resumed"] == 0
    accuracy = ["case", "solver", "elements", "tolerance", "status", "iterations", "error",
                "residual", "energy", "energy_evaluations", "gradient_evaluations",
                "jacobian_evaluations", "extrapolate", "negative_eigenvalues"]
    key = lambda r: (r["case"], r["solver"], int(r["elements"]), float(r["tolerance"]))
    cli_rows = {key(r): r for r in rows}
    for r in d["rows"]:
        c = cli_rows[key(r)]
        for k in accuracy:
            if k in ("case", "solver", "status"):
                assert r[k] == c[k], k
            else:
                assert float(r[k]) == float(c[k]) or (math.isnan(float(r[k])) and
                                                      math.isnan(float(c[k]))), (key(r), k)
    py_csv = list(csv.DictReader(open(py_out / "runs.csv")))
    assert len(py_csv) == len(rows)
    assert (py_out / "summary.txt").read_text().strip()
    with pytest.raises(ValueError, match="not both"):
        jointbench.run_suite("x.yaml", out=str(tmp_path / "z"), quick=True)


def test_pivot_sweep_script(tmp_path):
    out = tmp_path / "sweep.png"
    p = subprocess.run([sys.executable, os.path.join(ROOT, "paper", "pivot_sweep.py"), str(out),
                        "--points", "5"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lines = [l for l in p.stdout.splitlines() if l.startswith("kappa") and "free" not in l]
    assert len(lines) == 5
    angles = [float(l.split("angle")[1].split()[0]) for l in lines]
    # Stiffer pivots turn less: |phi| decreases with kappa, and stays within the soft limit.
    assert all(abs(a) > abs(b) for a, b in zip(angles, angles[1:]))
    assert all(-math.pi / 2 - 1e-9 < a < 0 for a in angles)
    assert out.stat().st_size > 10000


def bad_value(option):
    """A value outside the option's type or range."""
    kind = option["type"]
    if kind == "choice":
        return "bogus"
    if kind == "bool":
        return "maybe"
    below = option["min"] - 1 if math.isfinite(option["min"]) else option["max"] + 1
    return int(below) if kind == "int" else float(below)


def test_every_solver_option_is_a_keyword_with_the_command_line_checks():
    scene = jointbench.load_scene(TWO_LINK)
    options = jointbench.solver_options()
    names = [o["name"] for o in options]
    assert {"tolerance", "max_iterations", "max_seconds", "trajectory", "verbose",
            "trust_region", "linear_solver", "integrator", "metric"} <= set(names)
    listing = cli("solvers").stdout
    for o in options:
        assert o["flag"] == "--" + o["name"].replace("_", "-")
        assert f"\n    {o['name']}: {o['type']} " in listing, o["name"]
        solver = o["solvers"][0] if o["solvers"] else "newton-rtr"
        # The default is taken by solve and path (a keyword, not a TypeError).
        r = jointbench.solve(scene, solver=solver, elements=1, **{o["name"]: o["default"]})
        assert r.status != "invalid_input", (o["name"], r.message)
        assert len(jointbench.path(scene, to=1.0, steps=1, elements=1, solver=solver,
                                   **{o["name"]: o["default"]})) == 1
        # A bad value: ValueError with the command line's message, from every function.
        bad = bad_value(o)
        for call in (lambda **kw: jointbench.solve(scene, **kw),
                     lambda **kw: jointbench.critical(scene, **kw),
                     lambda **kw: jointbench.path(scene, to=1.0, steps=1, **kw)):
            with pytest.raises(ValueError) as e:
                call(solver=solver, **{o["name"]: bad})
            assert f"key '{o['flag']}': {o['name']} must be " in str(e.value), str(e.value)
        if o["type"] != "bool":  # a flag without a value on the command line
            p = cli("solve", TWO_LINK, "--solver", solver, f"{o['flag']}={bad}", check=False)
            assert p.returncode == 2
            with pytest.raises(ValueError) as e:
                jointbench.solve(scene, solver=solver, **{o["name"]: bad})
            assert str(e.value) == p.stderr.strip().splitlines()[-1]


def test_option_of_another_solver_is_rejected_like_the_command_line(tmp_path):
    scene = jointbench.load_scene(TWO_LINK)
    with pytest.raises(ValueError) as e:
        jointbench.solve(scene, solver="newton-rtr", metric="stiffness")
    p = cli("solve", TWO_LINK, "--solver", "newton-rtr", "--metric", "stiffness", check=False)
    assert p.returncode == 2 and str(e.value) == p.stderr.strip().splitlines()[-1]
    assert "metric is not an option of newton-rtr" in str(e.value)
    assert "metric is an option of gradient-flow-h1" in str(e.value)
    # A scene's option of another solver: SceneError-style FILE:LINE: key, when it is solved.
    text = open(TWO_LINK).read().replace("solver: {name: ceres-energy,",
                                         "solver: {name: newton-rtr, trust_region: dogleg,")
    assert "trust_region" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    with pytest.raises(ValueError, match=r"bad\.yaml:\d+: key 'solver\.trust_region': "
                                         r"trust_region is not an option of newton-rtr"):
        jointbench.solve(jointbench.load_scene(str(bad)))
    # A bad value in a scene: SceneError when it is read.
    bad.write_text(text.replace("trust_region: dogleg", "trust_region: dogleggy"))
    with pytest.raises(jointbench.SceneError, match=r"key 'solver\.trust_region': got 'dogleggy'"):
        jointbench.load_scene(str(bad))


def test_scene_options_round_trip_like_the_command_line(tmp_path):
    text = open(TWO_LINK).read().replace(
        "solver: {name: ceres-energy,",
        "solver: {name: ceres-energy, trust_region: dogleg, linear_solver: dense-qr,")
    path = tmp_path / "dogleg.yaml"
    path.write_text(text)
    r = jointbench.solve(jointbench.load_scene(str(path)), elements=4)
    out = tmp_path / "dogleg.json"
    assert cli("solve", str(path), "--elements", "4", "--json", str(out)).returncode == 0
    assert_same(r.to_dict(), json.loads(out.read_text()))
    flags = jointbench.solve(jointbench.load_scene(TWO_LINK), elements=4, solver="ceres-energy",
                             trust_region="dogleg", linear_solver="dense-qr").to_dict()
    assert flags.pop("file") == TWO_LINK
    expected = json.loads(out.read_text())
    expected.pop("file")
    assert_same(flags, expected)  # the keywords give the scene block's solve


def test_verify_equals_command_line(tmp_path):
    """verify() returns the JSON of `jointbench verify --json` (errors to 1e-12) and passes."""
    out = tmp_path / "verify.json"
    p = cli("verify", TWO_LINK, "--elements", "8,16", "--json", str(out))
    assert p.returncode == 0, p.stdout + p.stderr
    d = jointbench.verify(jointbench.load_scene(TWO_LINK), elements=[8, 16])
    assert_same(d, json.loads(out.read_text()))
    assert d["passed"] and abs(d["orders"]["position"] - 2) < 0.2
    with pytest.raises(ValueError):
        jointbench.verify(jointbench.load_scene(TWO_LINK), kinematics="spline")
