# SPDX-License-Identifier: MIT
"""VTK output (bench/harness/vtk_output.h) read back by VTK's own reader (vtkXMLPolyDataReader,
Debian's python3-vtk9): `solve --vtk`, `path --vtk` (with its .pvd) and `run --quick --vtk`.

Expected counts: points = sum_b (N_b + 1) + J, vertex cells = J, line cells = sum_b N_b; every
array finite. Expected values, independent of the code: the cantilever under an end moment M
(cantilever_moment.yaml, M = pi e_z, EI = 1) carries m = M and n = 0 in every element and a
curvature of M / EI; the chain's joint vertex carries the joint angle of `solve --json`.
"""
import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

vtk_xml = pytest.importorskip("vtkmodules.vtkIOXML", reason="python3-vtk9 is not installed "
                              "(tools/install-deps.sh installs it)")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
SCENES = os.path.join(ROOT, "data", "scenes")


def run(*args):
    p = subprocess.run([BINARY, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def read(path):
    r = vtk_xml.vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0, path
    return r.GetOutput()


def arrays(data):
    return {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}


def check_counts(poly, elements, joints):
    assert poly.GetNumberOfPoints() == sum(n + 1 for n in elements) + joints
    assert poly.GetNumberOfVerts() == joints
    assert poly.GetNumberOfLines() == sum(elements)
    assert poly.GetNumberOfCells() == joints + sum(elements)
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    assert np.isfinite(pts).all()
    point, cell = arrays(poly.GetPointData()), arrays(poly.GetCellData())
    assert {"d1", "d2", "d3", "beam", "node", "s"} <= set(point)
    assert {"kind", "beam", "strain_shear_axial", "curvature", "force", "moment", "joint_angle",
            "joint_slide", "joint_at_bound"} <= set(cell)
    for a in list(point.values()) + list(cell.values()):
        assert np.isfinite(a).all()
        assert len(a) in (poly.GetNumberOfPoints(), poly.GetNumberOfCells())
    d1, d2, d3 = point["d1"], point["d2"], point["d3"]
    np.testing.assert_allclose(np.cross(d1, d2), d3, atol=1e-12)  # right-handed, orthonormal
    return pts, point, cell


def test_solve_vtk_end_moment_closed_form(tmp_path):
    out = tmp_path / "m.vtp"
    run("solve", os.path.join(SCENES, "cantilever_moment.yaml"), "--solver", "newton-rtr",
        "--elements", "16", "--vtk", str(out))
    pts, point, cell = check_counts(read(out), [16], 0)
    assert (cell["kind"] == 0).all()
    np.testing.assert_allclose(cell["moment"], np.tile([0, 0, np.pi], (16, 1)), atol=1e-8)
    np.testing.assert_allclose(cell["force"], 0, atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(cell["curvature"], axis=1), np.pi, rtol=1e-8)
    np.testing.assert_allclose(point["s"][-1], 1.0)


@pytest.mark.parametrize("kinematics", ["midpoint", "helicoidal"])
def test_solve_vtk_tip_force_is_the_internal_force(tmp_path, kinematics):
    """A cantilever under a dead tip force F carries n = F in every element (n' = 0, n(L) = F),
    in both kinematics (the helicoidal chord's conjugate is R_n T^-T C (v - e3))."""
    scene = tmp_path / "tip.yaml"
    scene.write_text(open(os.path.join(ROOT, "data", "extremes", "tip-10.yaml")).read()
                     + f"kinematics: {kinematics}\n")
    out = tmp_path / "t.vtp"
    run("solve", str(scene), "--solver", "newton-rtr", "--elements", "8", "--vtk", str(out))
    _, _, cell = check_counts(read(out), [8], 0)
    np.testing.assert_allclose(cell["force"], np.tile([0, -10, 0], (8, 1)), atol=1e-7)


def test_solve_vtk_joint_vertex(tmp_path):
    out, js = tmp_path / "c.vtp", tmp_path / "c.json"
    scene = os.path.join(SCENES, "cylindrical.yaml")
    run("solve", scene, "--solver", "newton-rtr", "--elements", "8", "--vtk", str(out),
        "--json", str(js))
    sol = json.loads(js.read_text())
    elements = [b["elements"] for b in sol["beams"]]
    pts, point, cell = check_counts(read(out), elements, len(sol["joints"]))
    for k, j in enumerate(sol["joints"]):
        assert cell["kind"][k] == 1
        assert cell["joint_angle"][k] == pytest.approx(j["angle"], abs=1e-15)
        assert cell["joint_slide"][k] == pytest.approx(j["slide"], abs=1e-15)
        np.testing.assert_allclose(pts[sum(n + 1 for n in elements) + k],
                                   sol["beams"][k + 1]["nodes"][0], atol=1e-15)


def test_path_vtk_collection(tmp_path):
    d = tmp_path / "path"
    run("path", os.path.join(SCENES, "two_link_pivot.yaml"), "--to", "1", "--steps", "3",
        "--elements", "4", "--solver", "newton-rtr", "--csv", str(tmp_path / "p.csv"),
        "--vtk", str(d))
    root = ET.parse(d / "path.pvd").getroot()
    sets = root.findall("./Collection/DataSet")
    assert [float(s.get("timestep")) for s in sets] == pytest.approx([1 / 3, 2 / 3, 1])
    tips = []
    for s in sets:
        pts, _, _ = check_counts(read(d / s.get("file")), [4, 4], 1)
        tips.append(pts[9])  # the last node of beam 2
    assert tips[0][1] > tips[1][1] > tips[2][1]  # the tip goes down as the load grows


def test_run_vtk_writes_every_run(tmp_path):
    out = tmp_path / "q"
    run("run", "--quick", "--out", str(out), "--vtk", "--jobs", "2")
    with open(out / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    files = sorted(os.listdir(out / "vtk"))
    converged = [r for r in rows if r["status"] != "not_applicable"]
    assert len(files) == len(converged) > 0
    for f in files[:: max(1, len(files) // 12)]:
        poly = read(out / "vtk" / f)
        assert poly.GetNumberOfLines() > 0 and poly.GetNumberOfPoints() > poly.GetNumberOfLines()
