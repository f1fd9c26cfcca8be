// SPDX-License-Identifier: MIT
#include "bench/verify/manufactured_scene.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <sstream>

#include "bench/harness/build_info.h"
#include "bench/harness/merge.h"
#include "models/scene/scene_error.h"

namespace jb {
namespace {

YAML::Node Vector(const Vec3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

void WriteManufacturedScene(const Scene& scene, const VerifyResult& r, int elements,
                            const std::string& path) {
  if (scene.file.empty())
    throw InputError("<scene>", 0, "--write-scene",
                     "the scene was not read from a file; expected a scene file");
  YAML::Node doc = YAML::LoadFile(scene.file);
  doc["name"] = scene.name + "-manufactured";
  for (size_t b = 0; b < scene.beams.size(); ++b) doc["beams"][b]["elements"] = elements;
  doc["kinematics"] = scene.kinematics == Kinematics::kMidpoint ? "midpoint" : "helicoidal";
  if (!scene.plugins.empty()) {
    YAML::Node plugins(YAML::NodeType::Sequence);
    for (const std::string& p : scene.plugins) plugins.push_back(p);
    doc["plugins"] = plugins;
  }
  YAML::Node loads(YAML::NodeType::Sequence);
  for (size_t b = 0; b < scene.beams.size(); ++b) {
    YAML::Node load;
    load["type"] = "distributed_force";
    load["beam"] = scene.beams[b].id;
    YAML::Node poly(YAML::NodeType::Sequence);
    for (const Vec3& c : r.density_polynomials[b]) poly.push_back(Vector(c));
    load["polynomial"] = poly;
    loads.push_back(load);
  }
  YAML::Node tip;
  tip["type"] = "tip_force";
  tip["beam"] = scene.beams.back().id;
  tip["value"] = Vector(r.tip_force_W);
  loads.push_back(tip);
  doc["loads"] = loads;

  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << doc;
  char fit[32];
  std::snprintf(fit, sizeof fit, "%.1e", r.density_fit_error);
  std::ostringstream text;
  text << "# The manufactured problem of `jointbench verify` for " << scene.file << " ("
       << VersionLine() << "):\n"
       << "# its loads make the manufactured state exact (amplitude " << r.amplitude
       << " rad), the densities fitted by polynomials in s/l with a largest\n"
       << "# residual of " << fit << " of the density; `jointbench solve` on this file "
       << "reproduces verify's solve on " << elements << " elements.\n"
       << out.c_str() << "\n";
  WriteFileAtomically(path, text.str());
}

}  // namespace jb
