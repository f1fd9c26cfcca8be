# SPDX-License-Identifier: MIT
"""Figures computed by the jointbench binary (solve, path), N = 32 elements per beam:

    shapes_rollup               a cantilever rolled up by end moments M L / EI = 2 pi t
    shapes_elastica             a cantilever under a dead tip force -y, P L^2 / EI = 0.5 ... 10,
                                each shape labelled by its computed tip rotation
    shapes_joints               two_link_pivot, prismatic_stop, cylindrical (data/scenes) with
                                their joints, the reference configuration dashed
    shapes_3d                   a three-beam chain on two pivots under an out-of-plane tip
                                force, in the x-y and x-z views
    load_deflection_column      euler_column.yaml: `path --imperfection 1e-3` and the perfect
                                path against the clamped-free elastica
    load_deflection_cantilever  the tip-loaded cantilever's path against Bisshopp-Drucker
    solver_histories            residual against iteration per solver on two_link_pivot.yaml

Scenes are written to a temporary folder and solved with `jointbench solve SCENE --solver
newton-rtr --json OUT`; the reference configuration is the same scene at `--load-factor 0`.
"""
import csv
import math
import os
import subprocess
import tempfile

import analytic
import shapes
from style import DOUBLE, SINGLE, log_axis, method_style, plt, save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "data", "scenes")
ELEMENTS = 32
SECTION = "{EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0}"
ROLLUP_TURNS = (0.125, 0.25, 0.5, 0.75, 1.0)       # M L / EI = 2 pi t
ELASTICA_LOADS = (0.5, 1.0, 2.0, 5.0, 10.0)        # P L^2 / EI
COLUMN_CR = math.pi ** 2 / 4  # euler_column.yaml: P_cr = pi^2 EI / (4 L^2), lambda_cr (EA = GA)
COLUMN_TO = 1.6               # the path goes to P / P_cr = 1.6
TOLERANCE = 1e-10             # the solvers' default tolerance (jointbench solvers)
LENGTH = " / L"               # every beam of these scenes has L = 1

CANTILEVER = """name: {name}
beams:
  - id: b1
    length: 1.0
    elements: 32
    section: {section}
    direction: [1, 0, 0]
    normal: [0, 1, 0]
support: {{type: clamp}}
loads:
  - {{type: {load}, beam: b1, value: {value}}}
"""

THREE_BEAMS = """name: three-beams-3d
beams:
  - {{id: b1, length: 1.0, elements: 32, section: {section}, direction: [1, 0, 0], normal: [0, 0, 1]}}
  - {{id: b2, length: 1.0, elements: 32, section: {section}, rotation: identity}}
  - {{id: b3, length: 1.0, elements: 32, section: {section}, rotation: identity}}
support: {{type: clamp}}
joints:
  - {{type: pivot, axis: 1, kappa: 2.0, law: cosine}}   # about d_1 = z: bends in x-y
  - {{type: pivot, axis: 2, kappa: 2.0, law: cosine}}   # about d_2 = d_3 x d_1 = -y: bends in x-z
loads:
  - {{type: tip_force, beam: b3, value: [0, -0.6, -0.3]}}
"""


class BinaryError(Exception):
    pass


class Binary:
    """The jointbench command line, with a temporary folder for scenes and outputs."""

    def __init__(self, path, tmp):
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise BinaryError(f"{path}: no jointbench binary (build it with tools/build.sh, or "
                              "give --binary PATH or JB_BINARY); use --no-scenes to skip the "
                              "figures that solve scenes")
        self.path, self.tmp, self.count = path, tmp, 0

    def _run(self, args):
        p = subprocess.run([self.path, *args], capture_output=True, text=True)
        if p.returncode != 0:
            raise BinaryError(f"jointbench {' '.join(args)}: exit {p.returncode}: "
                              f"{p.stderr.strip()[-400:]}")
        return p

    def scene(self, text):
        self.count += 1
        path = os.path.join(self.tmp, f"scene{self.count}.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def solve(self, scene, *args):
        self.count += 1
        out = os.path.join(self.tmp, f"solution{self.count}.json")
        self._run(["solve", scene, "--elements", str(ELEMENTS), "--json", out, *args])
        return shapes.read_solution(out)

    def solved_and_reference(self, scene, solver="newton-rtr"):
        return (self.solve(scene, "--solver", solver),
                self.solve(scene, "--solver", solver, "--load-factor", "0"))

    def path_rows(self, scene, *args, solver="newton-rtr"):
        self.count += 1
        out = os.path.join(self.tmp, f"path{self.count}.csv")
        self._run(["path", scene, "--elements", str(ELEMENTS), "--solver", solver,
                   "--csv", out, *args])
        with open(out, newline="") as f:
            return [{k: (v if k == "status" else float(v)) for k, v in r.items()}
                    for r in csv.DictReader(f)]

    def solvers(self):
        lines = self._run(["solvers"]).stdout.splitlines()
        return [ln.split()[0] for ln in lines
                if ln and not ln[0].isspace() and ":" not in ln.split()[0]]


def cantilever(load, value, name):
    return CANTILEVER.format(name=name, section=SECTION, load=load, value=value)


def shapes_rollup(jb, folder, written):
    fig, ax = plt.subplots(figsize=(SINGLE, 3.0))
    for k, t in enumerate(ROLLUP_TURNS):
        m = 2 * math.pi * t
        scene = jb.scene(cantilever("tip_moment", f"[0, 0, {m!r}]", f"rollup-{t}"))
        sol = jb.solve(scene, "--solver", "newton-rtr")
        st = method_style(k)
        shapes.draw_chain(ax, sol, label=f"t = {t:g}", line=st["linestyle"], grey=st["color"],
                          unit=LENGTH)
    ax.plot([0, 1], [0, 0], "--", color="0.6", lw=0.9, label="reference")
    ax.set_aspect("equal", adjustable="box")
    ax.set_title("roll-up of a cantilever, end moment M L / EI = 2π t")
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), frameon=False)
    save(fig, folder, "shapes_rollup", written)


def shapes_elastica(jb, folder, written):
    fig, ax = plt.subplots(figsize=(SINGLE, 2.9))
    for k, p in enumerate(ELASTICA_LOADS):
        scene = jb.scene(cantilever("tip_force", f"[0, {-p!r}, 0]", f"elastica-{p}"))
        sol = jb.solve(scene, "--solver", "newton-rtr")
        rot = -math.degrees(shapes.tip_rotation(sol))
        exact = math.degrees(analytic.cantilever_tip_load(p)[0])
        st = method_style(k)
        shapes.draw_chain(ax, sol, line=st["linestyle"], grey=st["color"], unit=LENGTH,
                          label=f"P L²/EI = {p:g}: tip {rot:.1f}° (elastica {exact:.1f}°)")
    ax.plot([0, 1], [0, 0], "--", color="0.6", lw=0.9, label="reference")
    ax.set_aspect("equal", adjustable="box")
    ax.set_title("cantilever under a dead tip force −y: tip rotation")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False, ncol=1)
    save(fig, folder, "shapes_elastica", written)


def shapes_joints(jb, folder, written):
    names = [("two_link_pivot.yaml", "pivot (two_link_pivot.yaml)"),
             ("prismatic_stop.yaml", "prismatic at its stop (prismatic_stop.yaml)"),
             ("cylindrical.yaml", "cylindrical (cylindrical.yaml)")]
    fig, axes = plt.subplots(1, 3, figsize=(DOUBLE, 2.6))
    for ax, (name, title) in zip(axes, names):
        sol, ref = jb.solved_and_reference(os.path.join(SCENES, name))
        shapes.draw_chain(ax, sol, reference=ref, label="solved", unit=LENGTH)
        ax.set_ylim(min(ax.get_ylim()[0], -0.3), max(ax.get_ylim()[1], 0.3))
        ax.set_title(title)
    handles = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles.keys()), loc="lower center",
               ncol=len(handles), frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    save(fig, folder, "shapes_joints", written)


def shapes_3d(jb, folder, written):
    sol, ref = jb.solved_and_reference(jb.scene(THREE_BEAMS.format(section=SECTION)))
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE, 2.9))
    scale = shapes.extent([sol, ref])
    for ax, v in zip(axes, [(0, 1), (0, 2)]):
        shapes.draw_chain(ax, sol, view=v, reference=ref, label="solved", scale=scale,
                          unit=LENGTH)
        ax.set_title(f"{'xyz'[v[0]]}-{'xyz'[v[1]]} view")
    shapes.dedupe_legend(axes[0], loc="lower left")
    fig.suptitle("three beams on two pivots (about z, then about −y), tip force (0, −0.6, −0.3)",
                 fontsize=8)
    fig.tight_layout()
    save(fig, folder, "shapes_3d", written)


def stable_markers(ax, xs, ys, stable, marker, label, size=3.5, fill="k"):
    """Filled markers where the path is stable, open where it is not."""
    for want, face, suffix in ((1.0, fill, "stable"), (0.0, "white", "unstable")):
        pts = [(x, y) for x, y, s in zip(xs, ys, stable) if s == want]
        if pts:
            ax.plot([x for x, _ in pts], [y for _, y in pts], marker, ms=size, mec="k",
                    mfc=face, lw=0, label=f"{label}, {suffix}", zorder=3 if size < 4 else 2)


def load_deflection_column(jb, folder, written):
    scene = os.path.join(SCENES, "euler_column.yaml")
    to = f"{COLUMN_TO * COLUMN_CR!r}"
    bent = jb.path_rows(scene, "--to", to, "--steps", "16", "--imperfection", "1e-3")
    # ceres-energy keeps the perfect column straight past P_cr (the lateral gradient is zero
    # there); newton-rtr's inertia-corrected steps would leave the unstable branch.
    straight = jb.path_rows(scene, "--to", to, "--steps", "16", solver="ceres-energy")
    alphas = [math.radians(0.5 * i) for i in range(1, 231)]  # up to 115 degrees
    curve = [analytic.column_postbuckling(a) for a in alphas]
    curve = [c for c in curve if c[0] <= COLUMN_TO * 1.02]
    fig, ax = plt.subplots(figsize=(SINGLE, 2.8))
    ax.plot([0] + [c[1] for c in curve], [1] + [c[0] for c in curve], "k-", lw=1,
            label="elastica: P/P_cr = (2K/π)², δ/L = 2k/K")
    ax.plot([0, 0], [0, COLUMN_TO], "--", color="0.5", lw=0.9, label="straight branch")
    stable_markers(ax, [abs(r["tip_y"]) for r in bent], [r["lambda"] / COLUMN_CR for r in bent],
                   [r["stable"] for r in bent], "o", "imperfection 1e-3 (newton-rtr)")
    stable_markers(ax, [abs(r["tip_y"]) for r in straight],
                   [r["lambda"] / COLUMN_CR for r in straight], [r["stable"] for r in straight],
                   "s", "perfect (ceres-energy)", size=5.5, fill="0.6")
    ax.axhline(1.0, color="k", lw=0.5, ls=(0, (1, 2)))
    ax.text(0.55, 1.02, "P = P_cr = π² EI / (4 L²)", fontsize=5.5, va="bottom")
    ax.set_xlabel("lateral tip deflection |y_tip| / L")
    ax.set_ylabel("load P / P_cr")
    ax.set_xlim(-0.04, 0.9)
    ax.set_ylim(0, COLUMN_TO * 1.05)
    ax.set_title("clamped-free column (euler_column.yaml, N = 32)")
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), frameon=False, ncol=2)
    save(fig, folder, "load_deflection_column", written)


def load_deflection_cantilever(jb, folder, written):
    scene = jb.scene(cantilever("tip_force", "[0, -1.0, 0]", "elastica-path"))
    rows = jb.path_rows(scene, "--to", "10", "--steps", "20")
    exact = [analytic.cantilever_curve(0.5 * math.pi * i / 400) for i in range(1, 400)]
    exact = [e for e in exact if e[0] <= 10.2]
    loads = [e[0] for e in exact]
    fig, ax = plt.subplots(figsize=(SINGLE, 2.8))
    ax.plot(loads, [e[1] for e in exact], "k-", lw=1, label="transverse, elastica")
    ax.plot(loads, [1 - e[2] for e in exact], "k--", lw=1, label="axial, elastica")
    ps = [r["lambda"] for r in rows]
    stable_markers(ax, ps, [-r["tip_y"] for r in rows], [r["stable"] for r in rows], "o",
                   "transverse −y_tip / L")
    stable_markers(ax, ps, [1 - r["tip_x"] for r in rows], [r["stable"] for r in rows], "s",
                   "axial (L − x_tip) / L")
    ax.set_xlabel("load P L² / EI")
    ax.set_ylabel("tip deflection / L")
    ax.set_title("cantilever, dead tip force (Bisshopp–Drucker elastica)")
    ax.set_xlim(0, 10.2)
    ax.set_ylim(0, 1)
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), frameon=False, ncol=2)
    save(fig, folder, "load_deflection_cantilever", written)


def solver_histories(jb, folder, written):
    scene = os.path.join(SCENES, "two_link_pivot.yaml")
    fig, ax = plt.subplots(figsize=(SINGLE, 2.7))
    lowest = [TOLERANCE]
    for k, s in enumerate(jb.solvers()):
        sol = jb.solve(scene, "--solver", s, "--trajectory")
        r = [max(v, 1e-300) for v in sol["solver"].get("residual_trajectory", [])]
        if not r:
            continue
        lowest += r
        ax.semilogy(range(len(r)), r, ms=3, lw=0.9, label=f"{s} ({sol['solver']['iterations']} it.)",
                    **method_style(k))
    ax.axhline(TOLERANCE, color="k", lw=0.6, ls=(0, (1, 2)))
    ax.text(0.6, TOLERANCE / 1.6, f"tolerance {TOLERANCE:.0e}", fontsize=5.5, ha="center",
            va="top", transform=ax.get_yaxis_transform())
    ax.set_ylim(min(lowest) / 10, None)
    log_axis(ax.yaxis, 9)
    ax.set_xlabel("iteration")
    ax.set_ylabel("residual (Newton correction, positions / L, rad)")
    ax.set_title("solver histories, two_link_pivot.yaml, N = 32")
    ax.grid(True, which="major", lw=0.3)
    ax.legend(loc="upper right", frameon=False)
    save(fig, folder, "solver_histories", written)


FIGURES = (shapes_rollup, shapes_elastica, shapes_joints, shapes_3d, load_deflection_column,
           load_deflection_cantilever, solver_histories)


def one_figure(binary, folder, index):
    """Draw FIGURES[index] (a unit of work for a process pool); returns the files written."""
    written = []
    with tempfile.TemporaryDirectory(prefix="jb_figures_") as tmp:
        FIGURES[index](Binary(binary, tmp), folder, written)
    return written
