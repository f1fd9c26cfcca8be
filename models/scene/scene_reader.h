// SPDX-License-Identifier: MIT
// Reading and validating scene files (docs/design.md). This is the one place where the YAML keys
// of the contract are spelled out; everything downstream works on the immutable Scene.
//
// Errors: every bad input throws InputError, whose what() is
// `FILE:LINE: key 'x': what is wrong, expected what`. LINE is 1-based: the line of the offending
// value (of its key when the value is empty, or when the key itself is unknown or misplaced), or
// of the enclosing mapping when a required key is missing. `x` is a key path such as
// `beams[1].section.EA`, `joints[0].kappa` or `loads[2].beam`. Special keys: '<file>' (line 0)
// when the file cannot be read, '<yaml>' for a YAML syntax error or a second document, '<root>'
// when the document is not a mapping.
//
// Conventions decided here (the contract is silent on them):
// - numbers must be plain YAML scalars: a quoted "1.0" is a string, and is rejected;
// - integers (`elements`, `max_iterations`, a director index) must be written as integers: 32,
//   not 32.0 or 3.2e1;
// - `joints:` and `loads:` with an empty value (all entries commented out) mean no entries;
// - in a section {EA, GA, EI, GJ}, `GA` may be left out when both GA1 and GA2 are given, and
//   `EI` when both EI1 and EI2 are given; {E, G, S, I} needs all four, and GJ belongs to the
//   first form only (the second one gives GJ = 2 G I);
// - the pivot support's axis must be parallel to a reference director of the first beam, (9).
#pragma once

#include <string>
#include <vector>

#include "models/scene/scene.h"

namespace jb {

// Reads and validates the scene file at `path`; Scene::file is `path`. Throws InputError.
Scene ReadSceneFile(const std::string& path);

// Same, from a string; `file_label` is used as FILE in messages and stored in Scene::file.
// Relative paths of `plugins:` are relative to the folder of `file_label` (to the working
// directory when it has none).
Scene ReadSceneString(const std::string& yaml_text, const std::string& file_label);

// Loads the `plugins:` of the scene file at `path` (what ReadSceneFile does first) and nothing
// else; returns their paths. A file that cannot be read, is not YAML or not a mapping, or
// has a bad key elsewhere is left to ReadSceneFile (returns {}); a bad `plugins:` throws
// InputError as ReadSceneFile would.
std::vector<std::string> LoadScenePlugins(const std::string& path);

}  // namespace jb
