# SPDX-License-Identifier: MIT
# An out-of-tree jointbench plug-in: the joint type `cubic-pivot` (cubic_pivot.cc), built
# against an installed jointbench (README.md):
#   cmake -S examples/joint-plugin -B build-plugin -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-plugin
# gives build-plugin/libjointbench_cubic_pivot.so, for `jointbench solve --plugin` or a scene's
# `plugins:`.
cmake_minimum_required(VERSION 3.22)
project(jointbench_cubic_pivot LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The library, its headers and the compile options a plug-in must share with it (C++20,
# -march, the version and ABI macros of models/plugin.h) come with the imported target.
find_package(jointbench CONFIG REQUIRED)

# MODULE: a shared object to dlopen, not to link. It links libjointbench.so, so that it
# registers into the registry of the process that loads it.
add_library(jointbench_cubic_pivot MODULE cubic_pivot.cc)
target_link_libraries(jointbench_cubic_pivot PRIVATE jointbench::jointbench)
