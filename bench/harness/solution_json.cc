// SPDX-License-Identifier: MIT
#include "bench/harness/solution_json.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "bench/harness/build_info.h"
#include "bench/harness/joint_state.h"
#include "solvers/measure/force_residual.h"

namespace jb {
namespace {

nlohmann::json Vec(const Vec3& v) { return {v[0], v[1], v[2]}; }

// The contract keys type, angle, slide, at_bound; the joint's own state values by name (a
// universal joint's angle1, angle2); and the drawing hints of paper/shapes.py: the kind, the
// axes in world components at the state, and the names of the values to annotate.
nlohmann::json JointJson(const Problem& problem, const VecX& x, int k) {
  const JointState s = JointStateAt(problem, x, k);
  nlohmann::json j = {
      {"type", s.type}, {"angle", s.angle}, {"slide", s.slide}, {"at_bound", s.at_bound}};
  nlohmann::json names = nlohmann::json::array(), axes = nlohmann::json::array();
  for (const auto& [name, value] : s.values) {
    j[name] = value;
    names.push_back(name);
  }
  for (const Vec3& a : s.draw_axes) axes.push_back(Vec(a));
  j["draw"] = {{"kind", s.draw_kind}, {"axes", axes}, {"values", names}};
  return j;
}

}  // namespace

nlohmann::json ExtrapolationToJson(const ExtrapolationResult& r) {
  nlohmann::json beams = nlohmann::json::array(), joints = nlohmann::json::array();
  for (const ExtrapolatedBeam& b : r.beams) {
    const Mat3& D = b.tip_directors;
    beams.push_back({{"id", b.id},
                     {"tip",
                      {{"position", Vec(b.tip_position)},
                       {"directors", {Vec(D.col(0)), Vec(D.col(1)), Vec(D.col(2))}}}}});
  }
  for (const ExtrapolatedJoint& j : r.joints) {
    nlohmann::json o = {{"angle", j.angle}, {"slide", j.slide}};
    for (const NamedValue& v : j.values) o[v.name] = v.value;
    joints.push_back(o);
  }
  return {{"beams", beams},
          {"joints", joints},
          {"error_estimate", r.error_estimate},
          {"levels", r.levels}};
}

nlohmann::json SolutionToJson(const Problem& problem, const VecX& x, const Report& report) {
  const Scene& scene = problem.scene();
  nlohmann::json j;
  j["scene"] = scene.name;
  j["file"] = scene.file;
  j["kinematics"] = scene.kinematics == Kinematics::kMidpoint ? "midpoint" : "helicoidal";
  j["load_factor"] = problem.options().load_factor;
  j["solver"] = report.ToJson();
  j["energy"] = report.energy;
  j["residual"] = report.residual;
  j["elements"] = problem.total_elements();
  j["provenance"] = Provenance();
  const auto frames = NodeFrames(problem, x);
  j["beams"] = nlohmann::json::array();
  for (size_t b = 0; b < frames.size(); ++b) {
    const NodeFrame& tip = frames[b].back();
    const Mat3 R = tip.q.toRotationMatrix();
    nlohmann::json nodes = nlohmann::json::array();
    for (const NodeFrame& f : frames[b]) nodes.push_back(Vec(f.r_W));
    j["beams"].push_back({{"id", scene.beams[b].id},
                          {"elements", problem.beams()[b].elements},
                          {"tip",
                           {{"position", Vec(tip.r_W)},
                            {"directors", {Vec(R.col(0)), Vec(R.col(1)), Vec(R.col(2))}}}},
                          {"nodes", nodes}});
  }
  j["joints"] = nlohmann::json::array();
  for (int k = 0; k < problem.num_joints(); ++k) j["joints"].push_back(JointJson(problem, x, k));
  const SupportModel& s = problem.support();
  j["support"] = {{"type", s.type == SupportType::kClamp   ? "clamp"
                           : s.type == SupportType::kPivot ? "pivot"
                                                           : problem.scene().support.joint.type},
                  {"angle", s.block >= 0 ? x[problem.blocks()[s.block].offset] : 0.0}};
  if (s.joint) {  // a ground joint: its named state, as a joint's
    double coords[kMaxJointAmbient];
    SupportCoordinates(problem, x, coords);
    for (const NamedValue& v : s.joint->State(coords)) j["support"][v.name] = v.value;
  }
  return j;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write '" + path + "'");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("error while writing '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot move '" + tmp + "' to '" + path + "'");
}

}  // namespace jb
