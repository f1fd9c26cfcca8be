// SPDX-License-Identifier: MIT
#include "bench/harness/vtk_output.h"

#include <cstdio>
#include <sstream>

#include "bench/harness/joint_state.h"
#include "bench/harness/merge.h"
#include "models/element.h"

namespace jb {
namespace {

struct Cell {
  int kind = 0, beam = 0;
  Vec3 strain = Vec3::Zero(), curvature = Vec3::Zero(), force = Vec3::Zero(), moment = Vec3::Zero();
  double angle = 0, slide = 0;
  Vec3 rotation = Vec3::Zero();  // joints: the relative turn, a world rotation vector
  int at_bound = 0;
};

void Num(std::ostringstream& os, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  os << buf;
}

void Array(std::ostringstream& os, const char* type, const char* name, int components,
           const std::vector<double>& values) {
  os << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
     << components << "\" format=\"ascii\">\n          ";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) os << ((i % (3 * components)) ? " " : "\n          ");
    if (type[0] == 'I')
      os << static_cast<long long>(values[i]);
    else
      Num(os, values[i]);
  }
  os << "\n        </DataArray>\n";
}

}  // namespace

std::string ShapeVtp(const Problem& problem, const VecX& x) {
  const auto frames = NodeFrames(problem, x);
  const Scene& scene = problem.scene();
  std::vector<double> points, d[3], beam_of_point, node_of_point, arc;
  std::vector<int> first_point;
  for (size_t b = 0; b < frames.size(); ++b) {
    first_point.push_back(static_cast<int>(points.size() / 3));
    const double h = problem.beams()[b].h;
    for (size_t n = 0; n < frames[b].size(); ++n) {
      const NodeFrame& f = frames[b][n];
      const Mat3 R = f.q.toRotationMatrix();
      for (int i = 0; i < 3; ++i) points.push_back(f.r_W[i]);
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) d[k].push_back(R(i, k));
      beam_of_point.push_back(static_cast<double>(b));
      node_of_point.push_back(static_cast<double>(n));
      arc.push_back(n * h);
    }
  }
  std::vector<Cell> cells;
  std::vector<int> joint_points;
  for (int k = 0; k < problem.num_joints(); ++k) {
    const int child = problem.joint_layout(k).parent + 1;
    const NodeFrame& f = frames[child].front();
    const Mat3 R = f.q.toRotationMatrix();
    joint_points.push_back(static_cast<int>(points.size() / 3));
    for (int i = 0; i < 3; ++i) points.push_back(f.r_W[i]);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) d[j].push_back(R(i, j));
    beam_of_point.push_back(child);
    node_of_point.push_back(0);
    arc.push_back(0);
    const JointState s = JointStateAt(problem, x, k);
    Cell c;
    c.kind = 1;
    c.beam = child;
    c.angle = s.angle;
    c.slide = s.slide;
    c.at_bound = s.at_bound;
    // The child's start frame relative to the parent's end frame, against the reference, in
    // world components: R_P (R_rel R_rel,ref^T) R_P^T with R_rel = R_P^T R_C (any joint type).
    const BeamLayout& pl = problem.beams()[child - 1];
    const Quat qP = frames[child - 1].back().q, qP0 = pl.q_ref.back();
    const Quat qC0 = problem.beams()[child].q_ref.front();
    const Quat turn =
        qP * ((qP.conjugate() * f.q) * (qP0.conjugate() * qC0).conjugate()) * qP.conjugate();
    const Eigen::AngleAxisd aa(turn.normalized());
    c.rotation = aa.angle() * aa.axis();
    cells.push_back(c);
  }
  std::vector<std::pair<int, int>> lines;
  for (size_t b = 0; b < frames.size(); ++b) {
    const Section& sec = scene.beams[b].section;
    const double h = problem.beams()[b].h;
    for (size_t n = 0; n + 1 < frames[b].size(); ++n) {
      const NodeFrame &f0 = frames[b][n], &f1 = frames[b][n + 1];
      const double q0[4] = {f0.q.w(), f0.q.x(), f0.q.y(), f0.q.z()};
      const double q1[4] = {f1.q.w(), f1.q.x(), f1.q.y(), f1.q.z()};
      const ElementStrains<double> st =
          ComputeStrains(scene.kinematics, h, f0.r_W.data(), q0, f1.r_W.data(), q1);
      // The element's midpoint frame R_n exp(h kappa / 2) (q_e for the midpoint rule).
      const Vec3 phi = h * Vec3(st.kappa[0], st.kappa[1], st.kappa[2]);
      const Quat q_mid =
          f0.q * Quat(Eigen::AngleAxisd(0.5 * phi.norm(),
                                        phi.norm() > 0 ? phi.normalized() : Vec3::UnitZ()));
      const Mat3 R_mid = q_mid.normalized().toRotationMatrix();
      Cell c;
      c.beam = static_cast<int>(b);
      c.strain = Vec3(st.v[0], st.v[1], st.v[2] - 1.0);
      c.curvature = Vec3(st.kappa[0], st.kappa[1], st.kappa[2]) - sec.curvature0;
      const Vec3 N = sec.C().cwiseProduct(c.strain);
      if (scene.kinematics == Kinematics::kMidpoint) {
        c.force = R_mid * N;  // n . d(r_{n+1} - r_n) = h N . dv with v = R_e^T dr / h
      } else {
        // r_{n+1} - r_n = h R_n T(phi) v, so n = R_n T(phi)^-T N, and
        // T^-T a = a + phi x a / 2 + beta phi x (phi x a) = ApplyInverseT(-phi, a).
        const Vec3 minus_phi = -phi;
        Vec3 a;
        ApplyInverseT(minus_phi.data(), N.data(), a.data());
        c.force = f0.q.toRotationMatrix() * a;
      }
      c.moment = R_mid * sec.D().cwiseProduct(c.curvature);
      cells.push_back(c);
      lines.push_back(
          {first_point[b] + static_cast<int>(n), first_point[b] + static_cast<int>(n) + 1});
    }
  }
  const size_t np = points.size() / 3, nj = joint_points.size(), nl = lines.size();
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n"
     << "<!-- jointbench: scene '" << scene.name << "', " << frames.size() << " beams, " << nj
     << " joints (bench/harness/vtk_output.h) -->\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << np << "\" NumberOfVerts=\"" << nj << "\" NumberOfLines=\""
     << nl << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  os << "      <Points>\n";
  Array(os, "Float64", "position", 3, points);
  os << "      </Points>\n      <PointData Vectors=\"d3\">\n";
  Array(os, "Float64", "d1", 3, d[0]);
  Array(os, "Float64", "d2", 3, d[1]);
  Array(os, "Float64", "d3", 3, d[2]);
  Array(os, "Int32", "beam", 1, beam_of_point);
  Array(os, "Int32", "node", 1, node_of_point);
  Array(os, "Float64", "s", 1, arc);
  os << "      </PointData>\n      <CellData>\n";
  std::vector<double> kind, beam, strain, curvature, force, moment, angle, slide, rotation,
      at_bound;
  for (const Cell& c : cells) {
    kind.push_back(c.kind);
    beam.push_back(c.beam);
    for (int i = 0; i < 3; ++i) {
      strain.push_back(c.strain[i]);
      curvature.push_back(c.curvature[i]);
      force.push_back(c.force[i]);
      moment.push_back(c.moment[i]);
      rotation.push_back(c.rotation[i]);
    }
    angle.push_back(c.angle);
    slide.push_back(c.slide);
    at_bound.push_back(c.at_bound);
  }
  Array(os, "Int32", "kind", 1, kind);
  Array(os, "Int32", "beam", 1, beam);
  Array(os, "Float64", "strain_shear_axial", 3, strain);
  Array(os, "Float64", "curvature", 3, curvature);
  Array(os, "Float64", "force", 3, force);
  Array(os, "Float64", "moment", 3, moment);
  Array(os, "Float64", "joint_angle", 1, angle);
  Array(os, "Float64", "joint_slide", 1, slide);
  Array(os, "Float64", "joint_rotation", 3, rotation);
  Array(os, "Int32", "joint_at_bound", 1, at_bound);
  os << "      </CellData>\n";
  std::vector<double> vconn, voff, lconn, loff;
  for (size_t k = 0; k < nj; ++k) {
    vconn.push_back(joint_points[k]);
    voff.push_back(k + 1.0);
  }
  for (size_t e = 0; e < nl; ++e) {
    lconn.push_back(lines[e].first);
    lconn.push_back(lines[e].second);
    loff.push_back(2.0 * (e + 1));
  }
  os << "      <Verts>\n";
  Array(os, "Int64", "connectivity", 1, vconn);
  Array(os, "Int64", "offsets", 1, voff);
  os << "      </Verts>\n      <Lines>\n";
  Array(os, "Int64", "connectivity", 1, lconn);
  Array(os, "Int64", "offsets", 1, loff);
  os << "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return os.str();
}

void WriteShapeVtp(const std::string& path, const Problem& problem, const VecX& x) {
  WriteFileAtomically(path, ShapeVtp(problem, x));
}

void WritePvd(const std::string& path, const std::vector<std::pair<std::string, double>>& steps) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
        "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [file, t] : steps) {
    os << "    <DataSet timestep=\"";
    Num(os, t);
    os << "\" part=\"0\" file=\"" << file << "\"/>\n";
  }
  os << "  </Collection>\n</VTKFile>\n";
  WriteFileAtomically(path, os.str());
}

}  // namespace jb
