// SPDX-License-Identifier: MIT
// Where the figure scripts (paper/*.py) and the reference data (data/: scenes, suites,
// reference points, baselines) of this binary are. Installed (`cmake --install`), they are in
// PREFIX/share/jointbench, found from the location of the library itself (PREFIX/lib/
// libjointbench.so, by dladdr), so that bin/jointbench and the installed Python module find
// them wherever the prefix is, without the source tree; in a build tree, they are the source
// tree's. JB_DATA_DIR, when set, overrides both.
#pragma once

#include <string>

namespace jb {

// The folder holding paper/ and data/: JB_DATA_DIR, else the installed share/jointbench next
// to the library when it holds paper/figures.py, else the source tree the library was built
// from.
std::string DataDir();

// DataDir() + "/" + relative, e.g. DataFile("paper/figures.py").
std::string DataFile(const std::string& relative);

}  // namespace jb
