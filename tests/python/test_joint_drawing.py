# SPDX-License-Identifier: MIT
"""paper/shapes.py draws every joint from the solve JSON's hints (joints[k].draw: kind, axes,
values), with no table of joint types:

  * each part of a kind (pivot, sleeve, cross, ball, rigid, and an unknown one) is drawn as
    documented, a cross as two arms through the joint along its two axes, in every view;
  * the sleeve of a built-in slide is today's: from the parent's end to the child's start,
    extended to the shortest sleeve, along the slide axis when the slide is zero;
  * the annotation names the values of `draw.values` (φ1, φ2 of a universal joint);
  * the binary writes the hints: a universal joint's cross of two orthonormal axes and its
    angles, the cylindrical joint's shared director and slide axis; plot_shape draws them.

Run by ctest (test `python.module`, JB_BINARY set) or by hand:
  JB_BINARY=build/jointbench /usr/bin/python3 -m pytest -q tests/python/test_joint_drawing.py
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "paper")
SCENES = os.path.join(ROOT, "data", "scenes")
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
sys.path.insert(0, PAPER)

import shapes  # noqa: E402
from style import plt  # noqa: E402

SCALE = 2.0  # the drawings' extent below


def chain(gap=(0.0, 0.0, 0.0)):
    """A parent along x to (1, 0, 0) and a child from (1, 0, 0) + gap along x."""
    parent = np.array([[0.0, 0, 0], [0.5, 0, 0], [1.0, 0, 0]])
    child = parent + np.array([1.0, 0, 0]) + np.asarray(gap)
    return parent, child


def draw(joint, gap=(0.0, 0.0, 0.0), view=(0, 1)):
    fig, ax = plt.subplots()
    parent, child = chain(gap)
    shapes.draw_joint(ax, joint, parent, child, view, SCALE, {"sleeve": "0.45", "legend": True})
    lines = list(ax.lines)
    plt.close(fig)
    return lines


def joint(kind, axes=(), values=(), **state):
    j = {"type": state.pop("type", kind), "angle": 0.0, "slide": 0.0, "at_bound": False,
         "draw": {"kind": kind, "axes": [list(a) for a in axes], "values": list(values)}}
    j.update(state)
    return j


def segments(lines):
    """The two-point lines (sleeves, arms) as (start, end) pairs of their 2D data."""
    out = []
    for ln in lines:
        x, y = ln.get_xdata(), ln.get_ydata()
        if len(x) == 2:
            out.append((np.array([x[0], y[0]]), np.array([x[1], y[1]])))
    return out


def markers(lines):
    return [ln.get_marker() for ln in lines if len(ln.get_xdata()) == 1]


@pytest.mark.parametrize("view", [(0, 1), (0, 2), (1, 2)])
def test_a_cross_is_two_arms_along_its_axes(view):
    phi1 = 0.4
    a1 = np.array([0.0, 0, 1])
    a2 = np.array([math.sin(phi1), -math.cos(phi1), 0])  # -y turned about z by phi1
    lines = draw(joint("cross", [a1, a2]), view=view)
    arms = segments(lines)
    assert len(arms) == 2
    p = np.array([1.0, 0, 0])[list(view)]
    half = 0.5 * shapes.CROSS_FRACTION * SCALE
    for (s, e), a in zip(arms, (a1, a2)):
        np.testing.assert_allclose((s + e) / 2, p, atol=1e-15)  # through the joint
        np.testing.assert_allclose(e - s, 2 * half * a[list(view)], atol=1e-15)
    assert any(ln.get_label() == "cross (two axes)" for ln in lines)


def test_each_part_of_a_kind_has_its_mark():
    assert markers(draw(joint("pivot", [[0, 0, 1]]))) == ["o"]
    assert markers(draw(joint("rigid"))) == ["D"]
    assert markers(draw(joint("ball"))) == ["o"]
    assert markers(draw(joint("hinge-of-the-future"))) == ["*"]  # unknown: a star, no error
    both = draw(joint("pivot+sleeve", [[0, 0, 1], [1, 0, 0]]), gap=(0.1, 0, 0))
    assert markers(both) == ["o"]
    assert [ln.get_linewidth() for ln in both if len(ln.get_xdata()) == 2] == [5]


def test_a_sleeve_is_todays_and_follows_the_axis_at_zero_slide():
    # A slide of 0.05 along x: from the parent's end minus the extension to the child's start
    # plus it, the extension making the sleeve SLEEVE_FRACTION of the drawing long.
    half = 0.5 * shapes.SLEEVE_FRACTION * SCALE - 0.5 * 0.05
    (s, e), = segments(draw(joint("sleeve", [[1, 0, 0]]), gap=(0.05, 0, 0)))
    np.testing.assert_allclose(s, [1 - half, 0], atol=1e-15)
    np.testing.assert_allclose(e, [1.05 + half, 0], atol=1e-15)
    # Zero slide along an oblique axis: the sleeve lies along the axis, not the beam.
    c = np.array([0.6, 0.8, 0])
    (s, e), = segments(draw(joint("sleeve", [c])))
    d = (e - s) / np.linalg.norm(e - s)
    np.testing.assert_allclose(d, c[:2], atol=1e-15)
    # At its stop: a square at the sleeve's far end.
    assert "s" in markers(draw(joint("sleeve", [[1, 0, 0]], at_bound=True), gap=(0.05, 0, 0)))


def test_annotation_names_the_hinted_values():
    u = joint("cross", values=["angle1", "angle2"], type="universal", angle1=0.3, angle2=-0.25)
    assert shapes.joint_text(u) == "φ1 = 0.300 rad, φ2 = -0.250 rad"
    c = joint("pivot+sleeve", values=["angle", "slide"], type="cylindrical", angle=-0.5,
              slide=0.01, at_bound=True)
    assert shapes.joint_text(c) == "φ = -0.500 rad, δ = 0.01 (stop)"
    assert shapes.joint_text(joint("rigid")) == "rigid"


UNIVERSAL = """name: universal-cross
beams:
  - {id: b1, length: 1.0, elements: 8, section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0},
     direction: [1, 0, 0]}
  - {id: b2, length: 1.0, elements: 8, section: {EA: 1.0e4, GA: 1.0e4, EI: 1.0, GJ: 1.0},
     rotation: {axis: [1, 1, 0], angle: 0.3}}
joints:
  - {type: universal, axes: [1, 2], kappa: [0.8, 1.5], law: linear}
loads:
  - {type: tip_force, beam: b2, value: [0.2, -0.6, 0.5]}
"""


def solve(scene, out):
    if not os.path.exists(BINARY):
        pytest.skip(f"no binary at {BINARY}")
    p = subprocess.run([BINARY, "solve", str(scene), "--json", str(out)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        return json.load(f)


def test_the_binary_writes_a_universal_joints_cross(tmp_path):
    scene = tmp_path / "u.yaml"
    scene.write_text(UNIVERSAL)
    sol = solve(scene, tmp_path / "u.json")
    j = sol["joints"][0]
    assert j["type"] == "universal"
    for key in ("angle", "slide", "at_bound", "angle1", "angle2"):
        assert key in j
    assert j["draw"]["kind"] == "cross" and j["draw"]["values"] == ["angle1", "angle2"]
    a1, a2 = (np.array(a) for a in j["draw"]["axes"])
    np.testing.assert_allclose([a1 @ a1, a2 @ a2, a1 @ a2], [1, 1, 0], atol=1e-12)
    assert abs(j["angle1"]) > 0.05 and abs(j["angle2"]) > 0.05
    assert shapes.joint_text(j).startswith("φ1 = ")
    out = tmp_path / "u.png"
    shapes.plot_solution(sol, None, str(out))
    assert out.stat().st_size > 1000


def test_the_binary_writes_the_builtins_hints(tmp_path):
    sol = solve(os.path.join(SCENES, "cylindrical.yaml"), tmp_path / "c.json")
    j = sol["joints"][0]
    assert j["draw"]["kind"] == "pivot+sleeve" and j["draw"]["values"] == ["angle", "slide"]
    shared, slide = (np.array(a) for a in j["draw"]["axes"])
    np.testing.assert_allclose(shared, [0, 0, 1], atol=1e-9)  # d_2 = z stays z in the plane
    np.testing.assert_allclose(slide, [1, 0, 0], atol=0)      # space-fixed
    gap = np.array(sol["beams"][1]["nodes"][0]) - np.array(sol["beams"][0]["nodes"][-1])
    np.testing.assert_allclose(gap, j["slide"] * slide, atol=1e-12)
