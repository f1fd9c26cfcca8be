# SPDX-License-Identifier: MIT
"""Plug-ins from Python (bench/python/module.cc, models/plugin.h).

Run by ctest (test `python.plugin`) with PYTHONPATH=build/python and JB_CUBIC_PIVOT, the
example plug-in examples/joint-plugin/cubic_pivot.cc built in the build tree:
  * load_scene(path, plugins=[...]) loads the plug-in first and solves its joint type; the
    angle is the rigid-link root of k1 phi + k3 phi^3 = -F L cos(phi) (stiff beams);
  * plugins() lists it once, however often it is given;
  * a missing plug-in raises PluginError (a ValueError) with the command line's message.
"""
import math
import os

import pytest

import jointbench

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLUGIN = os.environ["JB_CUBIC_PIVOT"]
SCENE = os.path.join(ROOT, "examples", "joint-plugin", "cubic_pivot.yaml")


def rigid_link_angle():
    phi = 0.0
    for _ in range(100):
        phi -= (phi + 2 * phi**3 + math.cos(phi)) / (1 + 6 * phi * phi - math.sin(phi))
    return phi


def test_load_scene_with_plugins_solves_the_plugin_joint(tmp_path):
    text = open(SCENE).read().replace("plugins: [build/libjointbench_cubic_pivot.so]\n", "")
    assert "\nplugins:" not in text
    path = tmp_path / "cubic.yaml"
    path.write_text(text)
    with pytest.raises(jointbench.SceneError, match="key 'joints\\[0\\]"):
        jointbench.load_scene(str(path))  # without the plug-in: its keys are unknown
    scene = jointbench.load_scene(str(path), plugins=[PLUGIN])
    result = jointbench.solve(scene)
    joint = result.to_dict()["joints"][0]
    assert joint["type"] == "cubic-pivot"
    assert abs(joint["angle"] - rigid_link_angle()) < 1e-6
    jointbench.scene_from_yaml(text, plugins=[PLUGIN, PLUGIN])  # loaded already: a no-op
    assert [name for _, name in jointbench.plugins()] == ["cubic-pivot"]


def test_missing_plugin_raises_plugin_error(tmp_path):
    missing = str(tmp_path / "none.so")
    with pytest.raises(jointbench.PluginError, match=f"plug-in {missing}: no such file"):
        jointbench.load_plugin(missing)
    assert issubclass(jointbench.PluginError, ValueError)
