// SPDX-License-Identifier: MIT
// The joint type registry: a joint type is ONE description, registered once
// (models/joints/registry.cc, one line per type), from which everything else follows:
//   * the scene reader validates a joints[k] mapping against its keys (kind, range, default,
//     messages `FILE:LINE: key 'joints[k].KEY': ..., expected ...`) and runs its cross-key
//     check against the chain (models/scene/scene_reader.cc);
//   * Problem builds its JointModel with `make` and takes the joint's unknowns from the model's
//     coordinate blocks (models/problem.cc);
//   * outputs name its state after the model's coordinates and draw it with `draw_kind` and the
//     model's DrawAxes (bench/harness/joint_state.h, paper/shapes.py);
//   * `jointbench joints` lists it.
//
// Declaring a type (see models/joints/universal_joint.cc):
//   JointType UniversalJointType() {
//     return {"universal", "one line of doc",
//             {DirectorPairKey("axes", "..."), NumberListKey("kappa", 2, "...", "...").AtLeast(0),
//              ChoicesKey("law", {"cosine", "linear"}, 2, "...")},
//             "cross", /*check=*/nullptr,
//             [](const JointSpec& s, const JointFrames& f) { return std::make_unique<...>(...); }};
//   }
#pragma once

#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/joints/joint_spec.h"
#include "models/types.h"

namespace jb {

class JointModel;

// The kind of a key's value, as the scene file writes it.
enum class KeyKind {
  kNumber,        // a finite number, in [min, +inf) or (min, +inf)
  kDirector,      // a director index 1, 2 or 3
  kUnitVector,    // a non-zero 3-vector, normalised
  kChoice,        // one word of `choices`
  kBool,          // true | false
  kNumbers,       // a list of `size` numbers, each in the range (or one for all: broadcast)
  kDirectorPair,  // [i, j], two different director indices
  kChoices,       // one word of `choices` for all `size` items, or a list of `size` of them
};

struct JointKey {
  std::string name;
  KeyKind kind = KeyKind::kNumber;
  std::string expected;  // what the value must be, in messages ("a pivot spring stiffness > 0")
  std::string doc;       // one line
  bool required = true;
  JointValue default_value;
  std::string default_text;  // `jointbench joints`' default column when not the value's text
  double min = -std::numeric_limits<double>::infinity();  // numbers: the range
  bool min_exclusive = false;
  std::vector<std::string> choices;  // kChoice, kChoices
  int size = 0;                      // kNumbers, kChoices
  bool broadcast = false;            // kNumbers: one number stands for all `size` items

  JointKey Above(double m) const;                               // numbers > m
  JointKey AtLeast(double m) const;                             // numbers >= m
  JointKey Default(JointValue v, std::string text = "") const;  // optional, with this default
  JointKey OrOne() const;  // kNumbers: a single number is taken for every item
  bool Accepts(double x) const { return min_exclusive ? x > min : x >= min; }
};

// Key declarations; required unless .Default(...) is added (a choice defaults to its first
// word, a bool to false).
JointKey NumberKey(std::string name, std::string expected, std::string doc);
JointKey DirectorKey(std::string name, std::string doc);
JointKey UnitVectorKey(std::string name, std::string expected, std::string doc);
JointKey ChoiceKey(std::string name, std::vector<std::string> choices, std::string doc);
JointKey BoolKey(std::string name, std::string doc);
JointKey NumberListKey(std::string name, int size, std::string expected, std::string doc);
JointKey DirectorPairKey(std::string name, std::string doc);
JointKey ChoicesKey(std::string name, std::vector<std::string> choices, int size, std::string doc);

// The value type of a key and its default, as `jointbench joints` and docs/scenes.md show them.
std::string KeyTypeText(const JointKey& key);
std::string KeyDefaultText(const JointKey& key);

// What the factory and the cross-key check see of the chain.
struct JointFrames {
  Quat q_P_ref = Quat::Identity();  // the parent's end frame in the reference configuration
  Mat3 R_PC = Mat3::Identity();     // the child's reference frame relative to it (R_1^T)
};
struct JointChain {
  Mat3 R_PC = Mat3::Identity();  // the child beam's `rotation` (R_PC = R_1^T)
  int child = 1;                 // the child beam's index, for messages
};
struct JointCheckError {
  std::string key;      // the key at fault
  std::string message;  // "..., expected ..."
};

struct JointType {
  std::string name;  // the scene's `type`
  std::string doc;   // one line
  std::vector<JointKey> keys;
  std::string draw_kind;  // "rigid" | "pivot" | "sleeve" | "pivot+sleeve" | "cross" | "ball"
  // Optional check of the validated keys against the chain (nullptr: none).
  std::function<std::optional<JointCheckError>(const JointSpec&, const JointChain&)> check;
  // The joint's model from the validated keys and the frames.
  std::function<std::unique_ptr<JointModel>(const JointSpec&, const JointFrames&)> make;

  const JointKey* FindKey(const std::string& key) const;
};

// The registered types, in registration order: the built-ins (models/joints/registry.cc), then
// those of RegisterJointType. References to the elements stay valid when types are added.
const std::deque<JointType>& JointTypes();
// How many of JointTypes() are built in (the first ones).
size_t BuiltInJointTypeCount();
// Adds a type after the built-ins, for plug-ins (models/plugin.h): `jointbench joints`, the
// scene reader, its messages and MakeJointModel see it from then on. Throws
// std::invalid_argument, naming the type, for an empty or registered name, a missing `make`, a
// `draw_kind` not among those above, or a key named "type" or declared twice. Not to be called
// while another thread reads the registry (plug-ins are loaded at start-up).
void RegisterJointType(JointType type);
const JointType* FindJointType(const std::string& name);  // nullptr if unknown
std::vector<std::string> JointTypeNames();
// Every key of every type, "type" first, each once: the keys a joint mapping may hold.
std::vector<std::string> AllJointKeys();

// A spec built in code: checks the type, the keys, the kinds and ranges of `values` (an int is
// taken for a number) and fills the defaults. Throws std::invalid_argument saying what is wrong.
JointSpec MakeJointSpec(const std::string& type,
                        const std::vector<std::pair<std::string, JointValue>>& values);

// The joint's model (its type's `make`). Throws std::invalid_argument for an unknown type.
std::unique_ptr<JointModel> MakeJointModel(const JointSpec& spec, const Quat& q_P_ref,
                                           const Mat3& R_PC);

// (13): the child's frame keeps director `spec.Director(key)`, R_PC e_i = e_i within 1e-9; the
// check of the pivot and cylindrical joints.
std::optional<JointCheckError> CheckKeptDirector(const JointSpec& spec, const std::string& key,
                                                 const JointChain& chain);

}  // namespace jb
