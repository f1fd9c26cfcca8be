# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(jointbench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(GSL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(SQLite3 REQUIRED)
# Tests (BUILD_TESTING, from CTest) and the microbenchmarks (JB_BENCHMARKS) are on by default
# and optional: an install for plug-in authors needs neither GTest nor Google Benchmark.
include(CTest)
option(JB_BENCHMARKS "build the microbenchmarks jointbench_micro (needs Google Benchmark)" ON)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
if(JB_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# The tangent stiffness is forward-mode AD over 12 directions (models/tangent_model.h), whose
# Jet arithmetic wants vector units: x86-64-v3 (AVX2, FMA: any x86-64 from about 2015 on) by
# default, portable across machines of that level; -DJB_ARCH=native for the build machine's own,
# -DJB_ARCH= for the compiler's default. What each level buys is measured by
# bench/micro/stiffness_benchmark.cc (docs/performance.md).
set(JB_ARCH "x86-64-v3" CACHE STRING "-march= level (x86-64-v3, native, or empty)")
if(JB_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${JB_ARCH} JB_HAS_MARCH)
  if(JB_HAS_MARCH)
    add_compile_options(-march=${JB_ARCH})
    set(JB_MARCH_FLAG -march=${JB_ARCH})
  else()
    message(STATUS "jointbench: -march=${JB_ARCH} not supported by the compiler; not used")
  endif()
endif()

# Sanitizers and fuzzing (tools/sanitize.sh): JB_SANITIZE builds everything with
# AddressSanitizer and UndefinedBehaviorSanitizer (UB is fatal); JB_FUZZ (clang) adds the
# libFuzzer target jointbench_fuzz_scene and coverage-instruments the library for it.
option(JB_SANITIZE "build with -fsanitize=address,undefined" OFF)
option(JB_FUZZ "build the libFuzzer target jointbench_fuzz_scene (clang)" OFF)
if(JB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Sources are globbed per folder so that adding a joint, a solver or a case is adding one file.
# The library holds everything but the command-line entry point and the microbenchmarks.
# It is shared (libjointbench.so): a plug-in (models/plugin.h, docs/plugins.md) loaded with
# dlopen links it too and so registers its joint types and solvers into the one registry of
# the process. -fno-semantic-interposition lets the compiler inline and call directly within the
# library as in a static one (nothing interposes its symbols).
file(GLOB_RECURSE JB_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/models/*.cc ${CMAKE_SOURCE_DIR}/solvers/*.cc
     ${CMAKE_SOURCE_DIR}/bench/cases/*.cc ${CMAKE_SOURCE_DIR}/bench/harness/*.cc
     ${CMAKE_SOURCE_DIR}/bench/cli/*.cc ${CMAKE_SOURCE_DIR}/bench/verify/*.cc
     ${CMAKE_SOURCE_DIR}/bench/history/*.cc)
list(FILTER JB_LIB_SOURCES EXCLUDE REGEX ".*/bench/cli/main\\.cc$")
# The git revision and dirtiness of the tree as it is built (bench/harness/build_info.h): the
# script runs at every build and rewrites its output only when the text changes.
find_package(Git QUIET)
set(JB_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info_values.cc)
add_custom_target(jb_build_info ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${JB_BUILD_INFO}
          -DGIT=${GIT_EXECUTABLE} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${JB_BUILD_INFO}
  COMMENT "build info: git revision of the tree" VERBATIM)
add_library(jointbench_lib SHARED ${JB_LIB_SOURCES} ${JB_BUILD_INFO})
add_dependencies(jointbench_lib jb_build_info)
add_library(jointbench::jointbench ALIAS jointbench_lib)
set_target_properties(jointbench_lib PROPERTIES OUTPUT_NAME jointbench EXPORT_NAME jointbench
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION})
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition JB_HAS_NO_INTERPOSITION)
if(JB_HAS_NO_INTERPOSITION)
  target_compile_options(jointbench_lib PRIVATE -fno-semantic-interposition)
endif()
target_include_directories(jointbench_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jointbench>)
target_link_libraries(jointbench_lib PUBLIC Eigen3::Eigen Ceres::ceres GSL::gsl yaml-cpp
                      CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The performance history (bench/history/) stores runs in SQLite; only the library sees it.
target_link_libraries(jointbench_lib PRIVATE SQLite::SQLite3)
# What a plug-in must share with the library travels with the target (the installed one too):
# the C++ standard, the -march level (the Eigen alignment follows from it), and the version and
# -march that models/plugin.h embeds in the ABI string checked when a plug-in is loaded.
target_compile_features(jointbench_lib PUBLIC cxx_std_20)
target_compile_options(jointbench_lib PUBLIC ${JB_MARCH_FLAG})
target_compile_definitions(jointbench_lib PUBLIC JB_VERSION="${PROJECT_VERSION}"
                           JB_MARCH="${JB_MARCH_FLAG}")
# Version strings recorded in run records (bench/harness/run_record.cc), and the source folder
# of the tests: of this build tree only, not of the installed target.
target_compile_definitions(jointbench_lib PUBLIC
  $<BUILD_INTERFACE:JB_SOURCE_DIR="${CMAKE_SOURCE_DIR}">
  $<BUILD_INTERFACE:JB_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}">
  $<BUILD_INTERFACE:JB_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${JB_MARCH_FLAG}">
  $<BUILD_INTERFACE:JB_BUILD_TYPE="${CMAKE_BUILD_TYPE}">
  $<BUILD_INTERFACE:JB_CERES_VERSION="${Ceres_VERSION}">
  $<BUILD_INTERFACE:JB_GSL_VERSION="${GSL_VERSION}">
  $<BUILD_INTERFACE:JB_YAMLCPP_VERSION="${yaml-cpp_VERSION}">)

add_executable(jointbench bench/cli/main.cc)
target_link_libraries(jointbench PRIVATE jointbench_lib)
# Installed next to its library: bin/jointbench finds lib/libjointbench.so.
file(RELATIVE_PATH JB_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(jointbench PROPERTIES INSTALL_RPATH "$ORIGIN/${JB_BIN_TO_LIB}")

# `cmake --install build --prefix PREFIX`: bin/jointbench, lib/libjointbench.so*, the headers
# under include/jointbench/ with their in-tree paths (#include "models/joints/joint_model.h"),
# and the package lib/cmake/jointbench/ (find_package(jointbench CONFIG), target
# jointbench::jointbench). examples/joint-plugin/ is a project built against it.
install(TARGETS jointbench_lib EXPORT jointbenchTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS jointbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The figure scripts and the reference data, in share/jointbench/{paper,data}: the installed
# library finds them relative to itself (bench/harness/data_files.h), not in the source tree.
set(JB_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/jointbench)
file(RELATIVE_PATH JB_LIB_TO_DATA ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/jointbench)
target_compile_definitions(jointbench_lib PRIVATE JB_LIB_TO_DATA="${JB_LIB_TO_DATA}")
install(DIRECTORY paper/ DESTINATION ${JB_DATA_INSTALL_DIR}/paper
        FILES_MATCHING PATTERN "*.py" PATTERN "*.tex" PATTERN "README.md"
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY data/ DESTINATION ${JB_DATA_INSTALL_DIR}/data)
foreach(dir models solvers bench/cases bench/harness bench/cli)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jointbench/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
set(JB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jointbench)
install(EXPORT jointbenchTargets NAMESPACE jointbench:: DESTINATION ${JB_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/jointbenchConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/jointbenchConfig.cmake
                              INSTALL_DESTINATION ${JB_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_BINDIR)
# A plug-in must be built for this very version (models/plugin.h): ExactVersion.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/jointbenchConfigVersion.cmake
                                 COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/jointbenchConfig.cmake
              ${CMAKE_BINARY_DIR}/jointbenchConfigVersion.cmake DESTINATION ${JB_CMAKE_DIR})

file(GLOB_RECURSE JB_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/micro/*.cc)
# The microbenchmarks interpose malloc (bench/micro/allocation_benchmark.cc): not with ASan.
if(JB_BENCHMARKS AND JB_MICRO_SOURCES AND NOT JB_SANITIZE)
  add_executable(jointbench_micro ${JB_MICRO_SOURCES})
  target_link_libraries(jointbench_micro PRIVATE jointbench_lib benchmark::benchmark)
endif()

if(BUILD_TESTING)
# Test timeouts (ctest TIMEOUT, seconds): a hung test fails at its timeout instead of hanging
# CI. Each value is several times the test's duration on 2 loaded cores, and a test's outcome
# never depends on its speed below it (tests assert counts and events, not elapsed time):
#   300   every unit test (gtest, one process per test) but the heavy ones below; the slowest
#         took 23 s with `ctest -j2` beside two busy loops on 2 cores;
#   900   the four heavy end-to-end tests (JB_HEAVY_TESTS: the quick race, the signal-and-resume
#         runs, the N = 1e4 measure, the flows' step counts): 75 to 180 s in that run;
#   1800  the `long` mesh sweeps;
#   600   python.module, python.vtk, python.atomic_writes (one pytest process per file);
#   300   python.plugin, plugin.install (a few seconds; about 30 s);
#   1200  python.figures (figures.py and latexmk, each bounded at 300 s inside the test).
# The solvers' own time caps (600 s by default, Solver::Caps) are above the unit tests' timeout;
# the tests that use a smaller one (the explicit flows' 8 s and 120 s) set an iteration cap that
# decides first, or a time cap that must trip at the first check.
set(JB_TEST_TIMEOUT 300)
set(JB_HEAVY_TEST_TIMEOUT 900)
set(JB_LONG_TEST_TIMEOUT 1800)
set(JB_HEAVY_TESTS "Race.QuickRace*:Interrupt.SignalLeaves*:ConvergenceMeasure.CertifiesStiff*:GradientFlow.H1IterationCount*")
file(GLOB_RECURSE JB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cc)
add_executable(jointbench_tests ${JB_TEST_SOURCES} tests/support/screw_joint.cc)
target_link_libraries(jointbench_tests PRIVATE jointbench_lib GTest::gtest GTest::gtest_main
                      SQLite::SQLite3)  # the history migration test writes a version-1 file
# libjb_write_stall.so (tests/support/write_stall.cc): preloaded into a writer so that a test
# can kill or signal it in the middle of a write. Built without the sanitizer and fuzzer flags:
# it is loaded into processes of either kind.
add_library(jb_write_stall MODULE tests/support/write_stall.cc)
set_property(TARGET jb_write_stall PROPERTY COMPILE_OPTIONS "")
set_property(TARGET jb_write_stall PROPERTY LINK_OPTIONS "")
target_link_libraries(jb_write_stall PRIVATE ${CMAKE_DL_LIBS})
# Plug-ins of the tests (tests/models/plugin_test.cc): the example's cubic-pivot
# (examples/joint-plugin/cubic_pivot.cc, built here against the build tree), a solver
# (restarted-newton, with an option of its own), and bad ones that
# the loader must refuse: no entry symbol, another version, another ABI (-march), a register
# function that throws. The version and ABI ones only need models/plugin.h and Eigen's headers;
# the ABI one is compiled with another -march and nothing else.
add_library(jb_cubic_pivot MODULE examples/joint-plugin/cubic_pivot.cc)
target_link_libraries(jb_cubic_pivot PRIVATE jointbench_lib)
add_library(jb_plugin_solver MODULE tests/support/plugins/solver_plugin.cc)
target_link_libraries(jb_plugin_solver PRIVATE jointbench_lib)
add_library(jb_plugin_duplicate MODULE tests/support/plugins/duplicate_type.cc)
target_link_libraries(jb_plugin_duplicate PRIVATE jointbench_lib)
add_library(jb_plugin_no_entry MODULE tests/support/plugins/no_entry.cc)
add_library(jb_plugin_other_version MODULE tests/support/plugins/other_version.cc)
target_include_directories(jb_plugin_other_version PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(jb_plugin_other_version PRIVATE Eigen3::Eigen)
target_compile_definitions(jb_plugin_other_version PRIVATE JB_VERSION="${PROJECT_VERSION}"
                           JB_MARCH="${JB_MARCH_FLAG}")
set(JB_OTHER_ARCH x86-64)
if(JB_ARCH STREQUAL "x86-64")
  set(JB_OTHER_ARCH x86-64-v2)
endif()
add_library(jb_plugin_other_abi MODULE tests/support/plugins/other_abi.cc)
set_property(TARGET jb_plugin_other_abi PROPERTY COMPILE_OPTIONS -march=${JB_OTHER_ARCH})
set_property(TARGET jb_plugin_other_abi PROPERTY LINK_OPTIONS "")
target_include_directories(jb_plugin_other_abi PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(jb_plugin_other_abi PRIVATE Eigen3::Eigen)
target_compile_definitions(jb_plugin_other_abi PRIVATE JB_VERSION="${PROJECT_VERSION}"
                           JB_MARCH="-march=${JB_OTHER_ARCH}")
set(JB_TEST_PLUGINS jb_cubic_pivot jb_plugin_solver jb_plugin_duplicate jb_plugin_no_entry jb_plugin_other_version
                    jb_plugin_other_abi)
target_compile_definitions(jointbench_tests PRIVATE
  JB_BINARY="$<TARGET_FILE:jointbench>" JB_WRITE_STALL="$<TARGET_FILE:jb_write_stall>"
  JB_CUBIC_PIVOT="$<TARGET_FILE:jb_cubic_pivot>" JB_PLUGIN_SOLVER="$<TARGET_FILE:jb_plugin_solver>"
  JB_PLUGIN_DUPLICATE="$<TARGET_FILE:jb_plugin_duplicate>"
  JB_PLUGIN_NO_ENTRY="$<TARGET_FILE:jb_plugin_no_entry>"
  JB_PLUGIN_OTHER_VERSION="$<TARGET_FILE:jb_plugin_other_version>"
  JB_PLUGIN_OTHER_ABI="$<TARGET_FILE:jb_plugin_other_abi>" JB_OTHER_MARCH="-march=${JB_OTHER_ARCH}")
add_dependencies(jointbench_tests jointbench jb_write_stall ${JB_TEST_PLUGINS})
include(GoogleTest)
# Tests whose name contains "Long" sweep meshes and are labelled `long`; CI runs `-LE long`.
gtest_discover_tests(jointbench_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     TEST_FILTER "-*Long*:${JB_HEAVY_TESTS}"
                     PROPERTIES TIMEOUT ${JB_TEST_TIMEOUT})
gtest_discover_tests(jointbench_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     TEST_FILTER "${JB_HEAVY_TESTS}"
                     PROPERTIES TIMEOUT ${JB_HEAVY_TEST_TIMEOUT})
gtest_discover_tests(jointbench_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     TEST_FILTER "*Long*" TEST_SUFFIX ".long"
                     PROPERTIES LABELS long TIMEOUT ${JB_LONG_TEST_TIMEOUT})
# The out-of-tree plug-in as a researcher builds it (tests/plugin/install_test.sh): this build
# installed to a temporary prefix, examples/joint-plugin configured and built against that
# prefix only, the installed jointbench solving its scene with --plugin and with `plugins:`.
# About 30 s (the install, one compile); 300 s bounds a hang.
add_test(NAME plugin.install
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/plugin/install_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(plugin.install PROPERTIES LABELS plugin TIMEOUT ${JB_TEST_TIMEOUT})
endif()

# The Python module (bench/python/module.cc) into build/python/, against Debian's
# /usr/bin/python3 and pybind11-dev; its tests (tests/python, python3-pytest) run from ctest, one
# entry per file (python.module for test_module.py, ...). Not in the sanitizer build (an
# instrumented module cannot be loaded by an uninstrumented interpreter).
# pytest -rs lists every skip with its reason; JB_NO_SKIP=1 (set by .ci/run) makes a skip fail
# (tests/python/conftest.py).
option(JB_PYTHON "build the Python module (needs pybind11-dev, python3-dev)" ON)
if(JB_PYTHON AND NOT JB_SANITIZE AND NOT JB_FUZZ)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python of the module")
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set_target_properties(jointbench_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
    pybind11_add_module(jointbench_python MODULE bench/python/module.cc)
    target_link_libraries(jointbench_python PRIVATE jointbench_lib)
    set_target_properties(jointbench_python PROPERTIES OUTPUT_NAME jointbench
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    # Installed into the prefix's site-packages in Debian's layout, lib/python3.X/dist-packages,
    # which Debian's python3 searches under /usr/local; the module finds lib/libjointbench.so
    # relative to itself.
    set(JB_PYTHON_INSTALL_DIR
        ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
    file(RELATIVE_PATH JB_PY_TO_LIB ${CMAKE_INSTALL_PREFIX}/${JB_PYTHON_INSTALL_DIR}
         ${CMAKE_INSTALL_FULL_LIBDIR})
    set_target_properties(jointbench_python PROPERTIES INSTALL_RPATH "$ORIGIN/${JB_PY_TO_LIB}")
    install(TARGETS jointbench_python LIBRARY DESTINATION ${JB_PYTHON_INSTALL_DIR})
    # Its type stub beside it, in the build tree and installed.
    configure_file(bench/python/jointbench.pyi ${CMAKE_BINARY_DIR}/python/jointbench.pyi COPYONLY)
    install(FILES bench/python/jointbench.pyi DESTINATION ${JB_PYTHON_INSTALL_DIR})
    if(BUILD_TESTING)
    foreach(entry module:600 figures:1200 vtk:600 atomic_writes:600 plugin:300 history_report:300)
      string(REPLACE ":" ";" entry "${entry}")
      list(GET entry 0 name)
      list(GET entry 1 timeout)
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
                       ${CMAKE_SOURCE_DIR}/tests/python/test_${name}.py
               WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
      set_tests_properties(python.${name} PROPERTIES TIMEOUT ${timeout}
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;JB_BINARY=$<TARGET_FILE:jointbench>;JB_WRITE_STALL=$<TARGET_FILE:jb_write_stall>;JB_CUBIC_PIVOT=$<TARGET_FILE:jb_cubic_pivot>")
    endforeach()
    endif()
  else()
    message(WARNING "JB_PYTHON: pybind11-dev or python3-dev missing (tools/install-deps.sh "
                    "installs them); the Python module is not built")
  endif()
endif()

# The tree is formatted by .clang-format (tools/check-format.sh lists the files that are not).
if(BUILD_TESTING)
  add_test(NAME format COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check-format.sh)
  set_tests_properties(format PROPERTIES TIMEOUT ${JB_TEST_TIMEOUT})
endif()

if(JB_FUZZ)
  add_executable(jointbench_fuzz_scene tests/fuzz/scene_fuzzer.cc)
  target_link_libraries(jointbench_fuzz_scene PRIVATE jointbench_lib)
  target_link_options(jointbench_fuzz_scene PRIVATE -fsanitize=fuzzer)
endif()
