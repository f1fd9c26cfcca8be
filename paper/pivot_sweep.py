#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Sweep the pivot stiffness of data/scenes/two_link_pivot.yaml with the Python module and plot
the joint angle against kappa.

    PYTHONPATH=build/python /usr/bin/python3 paper/pivot_sweep.py [OUT.png|pdf] [--points K]

Scenes are immutable: each point is a new scene, made from the file's YAML text with its
`kappa` replaced. The rigid-joint limit (kappa -> infinity: angle 0) and the nearly free
pivot (kappa = 1e-8, solved too; the reader requires kappa > 0) bound the curve: there b2
hangs along the load, so the joint angle is -(pi/2 - theta_1), theta_1 the tip rotation of b1
under the unit force it then carries (0.461 rad at P L^2 / EI = 1). The script prints one
line per point and writes the figure.
"""
import argparse
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import jointbench  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "data", "scenes", "two_link_pivot.yaml")


def scene_with_kappa(text, kappa):
    new, n = re.subn(r"kappa: [0-9.eE+-]+", f"kappa: {kappa!r}", text)
    if n != 1:
        raise SystemExit(f"{SCENE}: expected one 'kappa:' key, found {n}")
    return jointbench.scene_from_yaml(new, f"{SCENE} (kappa = {kappa:g})")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="results/pivot_sweep.png")
    ap.add_argument("--points", type=int, default=13)
    ap.add_argument("--solver", default="newton-rtr")
    a = ap.parse_args(argv)
    text = open(SCENE).read()
    kappas = [10 ** (-2 + 4 * i / (a.points - 1)) for i in range(a.points)]
    angles = []
    for k in kappas:
        r = jointbench.solve(scene_with_kappa(text, k), solver=a.solver)
        if not r.converged:
            raise SystemExit(f"kappa = {k:g}: {r.status} ({r.message})")
        phi = r.to_dict()["joints"][0]["angle"]
        angles.append(phi)
        print(f"kappa {k:10.4g}  angle {phi:+.10f} rad  ({r.iterations} iterations, "
              f"{1e3 * r.wall_seconds:.1f} ms)")
    free = jointbench.solve(scene_with_kappa(text, 1e-8), solver=a.solver)  # kappa > 0
    phi_free = free.to_dict()["joints"][0]["angle"]
    print(f"kappa {1e-8:10.4g}  angle {phi_free:+.10f} rad  (the free pivot)")
    fig, ax = plt.subplots(figsize=(3.5, 2.6))
    ax.semilogx(kappas, [math.degrees(p) for p in angles], "o-", color="black", ms=4)
    ax.axhline(math.degrees(phi_free), ls="--", lw=0.8, color="grey")
    ax.text(kappas[-1], math.degrees(phi_free) + 3, r"nearly free pivot, $\kappa = 10^{-8}$", fontsize=7,
            color="grey", ha="right")
    ax.set_xlabel(r"pivot stiffness $\kappa$ [$F L$ / rad], $EI = 1$, $L = 1$")
    ax.set_ylabel(r"joint angle $\varphi$ [deg]")
    ax.set_title("two_link_pivot.yaml, tip force $-e_y$", fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    tmp = a.out + ".partial" + os.path.splitext(a.out)[1]
    fig.savefig(tmp, dpi=300)
    os.replace(tmp, a.out)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
