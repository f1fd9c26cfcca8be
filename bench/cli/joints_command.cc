// SPDX-License-Identifier: MIT
// `jointbench joints`: every registered joint type (models/joints/joint_type.h) with its scene
// keys, as `jointbench solvers` lists the solvers.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "models/joints/joint_type.h"

namespace jb {
namespace {

void PrintJointType(const JointType& t, std::ostream& out) {
  out << t.name << "\n    " << t.doc << "\n";
  if (t.keys.empty()) {
    out << "    keys: none besides `type`\n";
    return;
  }
  std::vector<std::vector<std::string>> rows = {{"key", "type", "default", "meaning"}};
  for (const JointKey& k : t.keys)
    rows.push_back({k.name, KeyTypeText(k), KeyDefaultText(k), k.doc});
  size_t width[3] = {0, 0, 0};
  for (const auto& r : rows)
    for (int c = 0; c < 3; ++c) width[c] = std::max(width[c], r[c].size());
  for (const auto& r : rows) {
    out << "    ";
    for (int c = 0; c < 3; ++c) out << r[c] << std::string(width[c] - r[c].size() + 2, ' ');
    out << r[3] << "\n";
  }
}

}  // namespace

void RegisterJointsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("joints", "list the joint types and their scene keys");
  cmd->callback([] {
    for (const JointType& t : JointTypes()) PrintJointType(t, std::cout);
    std::cout << "keys of joints[k] in a scene file (docs/scenes.md); `required` keys have no "
                 "default\n";
    CommandStatus() = 0;
  });
}

}  // namespace jb
