// SPDX-License-Identifier: MIT
// The Python module `jointbench`: bindings of the C++ core with pybind11, built
// by the same CMake build into build/python/ (`PYTHONPATH=build/python /usr/bin/python3`).
// Nothing is implemented twice: scenes are read by models/scene/scene_reader.h, options chosen
// by the command line's ChooseSolver (same validation, same messages), solutions written by
// the command line's SolutionToJson (so Result.to_dict() has the keys of `solve --json`),
// critical loads by solvers/analyses/buckling.h, load paths by solvers/analyses/continuation.h (the
// columns of `path --csv`), suites by bench/harness/runner.h.
//
//   load_plugin(path), plugins() -> list of (path, name): plug-ins (models/plugin.h)
//   load_scene(path, plugins=[]), scene_from_yaml(text, name="<string>", plugins=[]) -> Scene
//     (immutable); `plugins` are loaded first, as `--plugin` (a scene's own `plugins:` too)
//   solve(scene, solver=None, tolerance=None, elements=None, extrapolate=False, **options)
//     extrapolate: False, True (two Richardson levels, order 4) or 2, or 3 (N, 2N, 4N: order 6)
//     options: every solver option of the command line (solver_options(): max_iterations,
//     max_seconds, trajectory, verbose, trust_region, linear_solver, integrator, metric, ...),
//     load_factor  -> Result
//   solvers(), solver_options(), cases(),
//   critical(scene, elements=None, solver=None, **options) -> dict (options: also tolerance),
//   path(scene, to, steps, elements=None, imperfection=0.0, solver=None, **options) -> list,
//   verify(scene, elements=None, kinematics=None, extrapolate=False, amplitude=0 (from the scene),
//          solver=None, **options) -> dict (the JSON of `verify --json`; extrapolate as solve's),
//   run_suite(suite=None, out="results/run", quick=False, jobs=1, resume=False, plugins=[])
//     -> dict
//
// Errors: a bad scene raises jointbench.SceneError (a ValueError) with the command line's
// "FILE:LINE: key 'x': ..." message, a plug-in that cannot be loaded jointbench.PluginError (a
// ValueError) with the command line's "plug-in PATH: ..." message; bad options raise ValueError
// with the command line's message; an unknown keyword raises TypeError. The GIL is released during
// solves and suites. Ctrl-C: during solve/critical/path a SIGINT handler requests a cancel
// (solvers/cancel.h), the solver stops at its next iteration and KeyboardInterrupt is raised;
// during run_suite the runner's own handler finishes the runs in progress, keeps runs.csv valid
// (resume with resume=True) and KeyboardInterrupt is raised after.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <variant>

#include "bench/cases/analytic_case.h"
#include "bench/cli/commands.h"
#include "bench/harness/allocator.h"
#include "bench/harness/build_info.h"
#include "bench/harness/runner.h"
#include "bench/harness/solution_json.h"
#include "bench/harness/suite.h"
#include "bench/verify/manufactured.h"
#include "models/plugin.h"
#include "models/scene/scene_error.h"
#include "models/scene/scene_reader.h"
#include "solvers/analyses/buckling.h"
#include "solvers/analyses/continuation.h"
#include "solvers/analyses/extrapolation.h"
#include "solvers/cancel.h"

namespace py = pybind11;

namespace jb {
namespace {

// An immutable scene: the Python object holds a shared, const C++ scene.
struct PyScene {
  std::shared_ptr<const Scene> scene;
};

struct PyResult {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const Problem> problem;  // the solved mesh (the finest when extrapolated)
  VecX x;
  Report report;
  nlohmann::json json;  // SolutionToJson (+ "extrapolated")
};

py::object ToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// SIGINT requests a cancel while alive; Python's handler is restored after.
class SigintCancel {
 public:
  SigintCancel() {
    ClearCancel();
    struct sigaction sa {};
    sa.sa_handler = [](int) { RequestCancel(); };
    sigemptyset(&sa.sa_mask);
    installed_ = sigaction(SIGINT, &sa, &old_) == 0;
  }
  ~SigintCancel() {
    if (installed_) sigaction(SIGINT, &old_, nullptr);
  }
  SigintCancel(const SigintCancel&) = delete;
  SigintCancel& operator=(const SigintCancel&) = delete;

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

[[noreturn]] void RaiseKeyboardInterrupt() {
  ClearCancel();
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// A keyword argument as the text of its flag: bools as true/false, anything else as str()
// gives it; the command line's parsing then checks it (ChooseSolver).
std::string FlagText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  return py::str(v).cast<std::string>();
}

// The command line's solver flags from keyword arguments: one per option of
// DeclaredOptions(kCommandLineScope); `tolerance` is a named argument of solve (given here, or
// None) and a keyword of critical and path (nullptr). Unknown keywords are a TypeError.
SolverFlags FlagsFrom(const py::object& solver, const py::object* tolerance, const py::kwargs& kw,
                      double* load_factor) {
  SolverFlags f;
  if (!solver.is_none()) f.solver = solver.cast<std::string>();
  if (tolerance && !tolerance->is_none()) f.given["tolerance"] = FlagText(*tolerance);
  std::vector<std::string> keywords;
  for (const DeclaredOption& o : DeclaredOptions(kCommandLineScope))
    if (!tolerance || o.spec.name != "tolerance") keywords.push_back(o.spec.name);
  for (const auto& item : kw) {
    const std::string key = item.first.cast<std::string>();
    if (key == "load_factor" && load_factor) {
      *load_factor = item.second.cast<double>();
      continue;
    }
    if (std::find(keywords.begin(), keywords.end(), key) == keywords.end()) {
      std::string valid;
      for (const auto& k : keywords) valid += (valid.empty() ? "" : ", ") + k;
      throw py::type_error("unexpected keyword argument '" + key + "', expected one of " + valid +
                           (load_factor ? ", load_factor" : ""));
    }
    f.given[key] = FlagText(item.second);
  }
  return f;
}

// solver_options(): one dict per option of DeclaredOptions(kCommandLineScope): name, flag,
// type, default, choices (choice) or min/max (int, double), doc, solvers (empty: every solver).
py::list SolverOptionsPy() {
  py::list out;
  for (const DeclaredOption& o : DeclaredOptions(kCommandLineScope)) {
    const OptionSpec& s = o.spec;
    py::dict d;
    d["name"] = s.name;
    d["flag"] = s.FlagName();
    d["type"] = ToString(s.type);
    d["default"] = std::visit([](const auto& x) { return py::cast(x); }, s.default_value);
    if (s.type == OptionType::kChoice) d["choices"] = s.choices;
    if (s.type == OptionType::kInt || s.type == OptionType::kDouble) {
      d["min"] = s.min;
      d["max"] = s.max;
      d["min_exclusive"] = s.min_exclusive;
    }
    d["doc"] = s.doc;
    d["solvers"] = o.solvers;
    out.append(d);
  }
  return out;
}

SolverChoice Choose(const Scene& scene, const SolverFlags& f) {
  try {
    return ChooseSolver(scene, f);
  } catch (const InputError& e) {
    throw py::value_error(e.what());
  }
}

int Elements(const py::object& elements) {
  if (elements.is_none()) return 0;
  const int n = elements.cast<int>();
  if (n < 1) throw py::value_error("elements must be a positive integer, got " + std::to_string(n));
  return n;
}

// extrapolate=False|True|2|3: the Richardson levels (False, None, 0: none; True: 2). Booleans
// (Python's and numpy's) by their truth; integers (any with __index__, numpy's included) must
// be 0, 2 or 3.
int ExtrapolationLevels(const py::object& e) {
  if (e.is_none()) return 0;
  const bool numpy_bool = py::hasattr(e, "dtype") && py::hasattr(e.attr("dtype"), "kind") &&
                          py::str(e.attr("dtype").attr("kind")).cast<std::string>() == "b";
  if (PyBool_Check(e.ptr()) || numpy_bool) return PyObject_IsTrue(e.ptr()) ? 2 : 0;
  if (PyIndex_Check(e.ptr())) {
    const Py_ssize_t levels = PyNumber_AsSsize_t(e.ptr(), nullptr);  // clipped, never raises
    if (levels == 0 || levels == 2 || levels == 3) return static_cast<int>(levels);
  }
  throw py::value_error("extrapolate must be False, True, 0, 2 or 3, got " +
                        py::repr(e).cast<std::string>());
}

PyResult Solve(const PyScene& s, const py::object& solver, const py::object& tolerance,
               const py::object& elements, const py::object& extrapolate, const py::kwargs& kw) {
  const int levels = ExtrapolationLevels(extrapolate);
  double load_factor = 1.0;
  const SolverFlags flags = FlagsFrom(solver, &tolerance, kw, &load_factor);
  const SolverChoice choice = Choose(*s.scene, flags);
  const int n = Elements(elements);
  PyResult r;
  r.scene = s.scene;
  {
    py::gil_scoped_release release;
    SigintCancel cancel;
    const auto solver_impl = MakeSolver(choice.name);
    if (levels) {
      const ExtrapolationResult e = SolveExtrapolated(*s.scene, {n, load_factor, {}}, *solver_impl,
                                                      choice.options, nullptr, levels);
      r.problem =
          std::make_shared<const Problem>(e.finest_scene, AssemblyOptions{0, load_factor, {}});
      r.x = e.x_fine();
      r.report = e.Total();
      r.json = SolutionToJson(*r.problem, r.x, r.report);
      r.json["extrapolated"] = ExtrapolationToJson(e);
    } else {
      r.problem = std::make_shared<const Problem>(*s.scene, AssemblyOptions{n, load_factor, {}});
      r.x = r.problem->x_ref();
      r.report = solver_impl->Solve(*r.problem, choice.options, &r.x);
      r.json = SolutionToJson(*r.problem, r.x, r.report);
    }
  }
  if (r.report.status == SolverStatus::kInterrupted) RaiseKeyboardInterrupt();
  if (r.report.status == SolverStatus::kInvalidInput) throw py::value_error(r.report.message);
  return r;
}

int BeamIndex(const PyResult& r, int beam) {
  const int nb = static_cast<int>(r.problem->beams().size());
  const int b = beam < 0 ? nb + beam : beam;
  if (b < 0 || b >= nb)
    throw py::index_error("beam " + std::to_string(beam) + " out of range: the scene has " +
                          std::to_string(nb) + " beams");
  return b;
}

py::array_t<double> Nodes(const PyResult& r, int beam) {
  const int b = BeamIndex(r, beam);
  const auto frames = NodeFrames(*r.problem, r.x);
  py::array_t<double> out({static_cast<py::ssize_t>(frames[b].size()), py::ssize_t(3)});
  auto a = out.mutable_unchecked<2>();
  for (size_t n = 0; n < frames[b].size(); ++n)
    for (int i = 0; i < 3; ++i) a(n, i) = frames[b][n].r_W[i];
  return out;
}

py::array_t<double> Directors(const PyResult& r, int beam) {
  const int b = BeamIndex(r, beam);
  const auto frames = NodeFrames(*r.problem, r.x);
  py::array_t<double> out(
      {static_cast<py::ssize_t>(frames[b].size()), py::ssize_t(3), py::ssize_t(3)});
  auto a = out.mutable_unchecked<3>();
  for (size_t n = 0; n < frames[b].size(); ++n) {
    const Mat3 R = frames[b][n].q.toRotationMatrix();
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) a(n, k, i) = R(i, k);  // directors d_k as rows
  }
  return out;
}

py::array_t<double> Tip(const PyResult& r, int beam) {
  const Vec3 t = TipPosition(*r.problem, r.x, BeamIndex(r, beam));
  py::array_t<double> out(3);
  auto a = out.mutable_unchecked<1>();
  for (int i = 0; i < 3; ++i) a(i) = t[i];
  return out;
}

// A CSV header and row of the command line as a dict: integers, floats, else strings.
py::dict CsvDict(const std::string& header, const std::string& row) {
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) f.push_back(item);
    return f;
  };
  const auto keys = split(header), values = split(row);
  py::dict d;
  for (size_t i = 0; i < keys.size() && i < values.size(); ++i) {
    const std::string& v = values[i];
    size_t used = 0;
    try {
      const long long k = std::stoll(v, &used);
      if (used == v.size()) {
        d[py::str(keys[i])] = k;
        continue;
      }
      const double x = std::stod(v, &used);
      if (used == v.size()) {
        d[py::str(keys[i])] = x;
        continue;
      }
    } catch (const std::exception&) {
    }
    d[py::str(keys[i])] = v;
  }
  return d;
}

py::object Critical(const PyScene& s, const py::object& elements, const py::object& solver,
                    const py::kwargs& kw) {
  const SolverChoice c = Choose(*s.scene, FlagsFrom(solver, nullptr, kw, nullptr));
  BucklingOptions bo;
  bo.elements_override = Elements(elements);
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    SigintCancel cancel;
    const BucklingResult r = FindCriticalLoad(*s.scene, *MakeSolver(c.name), c.options, bo);
    j = BucklingToJson(*s.scene, bo, r);
  }
  if (CancelRequested()) RaiseKeyboardInterrupt();
  return ToPython(j);
}

// verify(scene, elements=None, kinematics=None, extrapolate=False, amplitude=0 (from the scene),
// solver=None,
// **options): the JSON of `jointbench verify --json`; elements None: DefaultVerifyMeshes.
py::object VerifyPy(const PyScene& s, const py::object& elements, const py::object& kinematics,
                    const py::object& extrapolate, double amplitude, const py::object& solver,
                    const py::kwargs& kw) {
  Scene scene = *s.scene;
  if (!kinematics.is_none()) {
    const std::string k = kinematics.cast<std::string>();
    if (k != "midpoint" && k != "helicoidal")
      throw py::value_error("kinematics must be 'midpoint' or 'helicoidal', got '" + k + "'");
    scene.kinematics = k == "midpoint" ? Kinematics::kMidpoint : Kinematics::kHelicoidal;
  }
  const SolverChoice c = Choose(scene, FlagsFrom(solver, nullptr, kw, nullptr));
  VerifyOptions o;
  o.extrapolate_levels = ExtrapolationLevels(extrapolate);
  o.elements = elements.is_none() ? DefaultVerifyMeshes(o.extrapolate_levels)
                                  : elements.cast<std::vector<int>>();
  o.amplitude = amplitude;
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    SigintCancel cancel;
    j = VerifyToJson(scene, c.name, Verify(scene, *MakeSolver(c.name), c.options, o));
  }
  if (CancelRequested()) RaiseKeyboardInterrupt();
  return ToPython(j);
}

py::list Path(const PyScene& s, double to, int steps, const py::object& elements,
              double imperfection, const py::object& solver, const py::kwargs& kw) {
  const SolverChoice c = Choose(*s.scene, FlagsFrom(solver, nullptr, kw, nullptr));
  if (steps < 1) throw py::value_error("steps must be >= 1, got " + std::to_string(steps));
  PathOptions po;
  po.lambda_end = to;
  po.steps = steps;
  po.elements_override = Elements(elements);
  po.imperfection = imperfection;
  std::vector<std::string> rows;
  {
    py::gil_scoped_release release;
    SigintCancel cancel;
    FollowPath(*s.scene, *MakeSolver(c.name), c.options, po,
               [&](const PathPoint& p) { rows.push_back(PathCsvRow(p)); });
  }
  if (CancelRequested()) RaiseKeyboardInterrupt();
  const std::string header = PathCsvHeader(*s.scene);
  py::list out;
  for (const std::string& row : rows) out.append(CsvDict(header, row));
  return out;
}

void LoadPlugins(const std::vector<std::string>& paths) {
  for (const std::string& p : paths) LoadPlugin(p);
}

py::dict RunSuitePy(const py::object& suite, const std::string& out, bool quick, int jobs,
                    bool resume, const std::vector<std::string>& plugins) {
  LoadPlugins(plugins);
  if (quick && !suite.is_none()) throw py::value_error("give a suite file or quick=True, not both");
  if (jobs < 1) throw py::value_error("jobs must be >= 1, got " + std::to_string(jobs));
  const Suite s = quick             ? QuickSuite()
                  : suite.is_none() ? DefaultSuite()
                                    : ReadSuiteFile(suite.cast<std::string>());
  RunnerOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.resume = resume;
  o.command_line = "python: jointbench.run_suite(" +
                   (suite.is_none() ? std::string("None") : suite.cast<std::string>()) +
                   ", out=" + out + (quick ? ", quick=True" : "") + ")";
  RunnerResult r;
  {
    py::gil_scoped_release release;
    r = RunSuite(s, o);  // installs its own SIGINT handler; writes summary.txt and .json
  }
  if (r.interrupted) {
    PyErr_SetString(
        PyExc_KeyboardInterrupt,
        ("suite interrupted: resume with run_suite(..., resume=True, out='" + out + "')").c_str());
    throw py::error_already_set();
  }
  py::list rows;
  for (const RunRow& row : r.rows) rows.append(CsvDict(RunCsvHeader(), ToCsvLine(row)));
  py::dict d;
  d["out"] = out;
  d["executed"] = r.executed;
  d["resumed"] = r.skipped;
  d["rows"] = rows;
  return d;
}

}  // namespace
}  // namespace jb

PYBIND11_MODULE(jointbench, m) {
  using namespace jb;
  // Each solve's buffers reused by the next, as in the command line (bench/harness/allocator.h):
  // importing the module keeps freed heap mapped in the whole process (up to 256 MB);
  // JB_KEEP_FREED_MEMORY=0 before the import keeps glibc's defaults. Said in the docstring.
  KeepFreedMemory();
  m.doc() =
      "jointbench: equilibria of chains of geometrically exact beams with joints "
      "(the C++ core's scenes, solvers and suites; docs/design.md). Importing it keeps freed "
      "heap memory mapped for the next solve (up to 256 MB; JB_KEEP_FREED_MEMORY=0 before the "
      "import keeps glibc's defaults; docs/performance.md, The allocator)";
  // The version of the C++ core this module was built with, and where it comes from
  // (bench/harness/build_info.h): the same values as `jointbench --version`.
  m.attr("__version__") = BuildVersion();
  m.attr("__revision__") = std::string(BuildRevision());
  static py::exception<InputError> scene_error(m, "SceneError", PyExc_ValueError);
  static py::exception<PluginError> plugin_error(m, "PluginError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      scene_error(e.what());
    } catch (const PluginError& e) {
      plugin_error(e.what());
    }
  });

  py::class_<PyScene>(m, "Scene", "an immutable scene (the YAML of data/scenes, docs/design.md)")
      .def_property_readonly("name", [](const PyScene& s) { return s.scene->name; })
      .def_property_readonly("file", [](const PyScene& s) { return s.scene->file; })
      .def_property_readonly("beams",
                             [](const PyScene& s) {
                               std::vector<std::string> ids;
                               for (const BeamSpec& b : s.scene->beams) ids.push_back(b.id);
                               return ids;
                             })
      .def_property_readonly("elements",
                             [](const PyScene& s) {
                               std::vector<int> n;
                               for (const BeamSpec& b : s.scene->beams) n.push_back(b.elements);
                               return n;
                             })
      .def_property_readonly("num_joints", [](const PyScene& s) { return s.scene->joints.size(); })
      .def("__repr__", [](const PyScene& s) {
        return "<jointbench.Scene '" + s.scene->name + "', " +
               std::to_string(s.scene->beams.size()) + " beams, " +
               std::to_string(s.scene->joints.size()) + " joints>";
      });

  py::class_<PyResult>(m, "Result", "a solved scene")
      .def_property_readonly("converged", [](const PyResult& r) { return r.report.converged(); })
      .def_property_readonly("status", [](const PyResult& r) { return ToString(r.report.status); })
      .def_property_readonly("message", [](const PyResult& r) { return r.report.message; })
      .def_property_readonly("residual", [](const PyResult& r) { return r.report.residual; })
      .def_property_readonly("iterations", [](const PyResult& r) { return r.report.iterations; })
      .def_property_readonly("wall_seconds",
                             [](const PyResult& r) { return r.report.wall_seconds; })
      .def_property_readonly("energy", [](const PyResult& r) { return r.report.energy; })
      .def_property_readonly("stable",
                             [](const PyResult& r) {
                               return r.report.negative_eigenvalues < 0
                                          ? py::object(py::none())
                                          : py::bool_(r.report.negative_eigenvalues == 0);
                             })
      .def("tip_position", &Tip, py::arg("beam") = -1, "tip of a beam, numpy (3,)")
      .def("nodes", &Nodes, py::arg("beam") = 0, "node positions of a beam, numpy (N+1, 3)")
      .def("directors", &Directors, py::arg("beam") = 0,
           "directors d1, d2, d3 (rows) at the nodes of a beam, numpy (N+1, 3, 3)")
      .def(
          "to_dict", [](const PyResult& r) { return ToPython(r.json); },
          "the JSON of `jointbench solve --json`, as a dict")
      .def("__repr__",
           [](const PyResult& r) { return "<jointbench.Result " + r.report.BriefReport() + ">"; });

  m.def(
      "load_plugin", [](const std::string& path) { LoadPlugin(path); }, py::arg("path"),
      "load a plug-in PATH.so (its joint types and solvers); raises PluginError");
  m.def(
      "plugins",
      [] {
        py::list out;
        for (const LoadedPlugin& p : LoadedPlugins()) out.append(py::make_tuple(p.path, p.name));
        return out;
      },
      "the loaded plug-ins: (canonical path, name) in load order");
  m.def(
      "load_scene",
      [](const std::string& path, const std::vector<std::string>& plugins) {
        LoadPlugins(plugins);
        return PyScene{std::make_shared<const Scene>(ReadSceneFile(path))};
      },
      py::arg("path"), py::arg("plugins") = std::vector<std::string>{},
      "read a scene file (YAML), after loading `plugins`; raises SceneError, PluginError");
  m.def(
      "scene_from_yaml",
      [](const std::string& text, const std::string& name,
         const std::vector<std::string>& plugins) {
        LoadPlugins(plugins);
        return PyScene{std::make_shared<const Scene>(ReadSceneString(text, name))};
      },
      py::arg("text"), py::arg("name") = "<string>",
      py::arg("plugins") = std::vector<std::string>{},
      "a scene from YAML text, after loading `plugins`");
  m.def("solve", &Solve, py::arg("scene"), py::arg("solver") = py::none(),
        py::arg("tolerance") = py::none(), py::arg("elements") = py::none(),
        py::arg("extrapolate") = false,
        "solve a scene; options: the solver options of solver_options() and load_factor");
  m.def(
      "solvers", [] { return SolverNames(); }, "the solver names");
  m.def("solver_options", &SolverOptionsPy,
        "the solver options (keyword arguments of solve, critical, path): name, flag, type, "
        "default, choices or min/max, doc, solvers (empty: every solver)");
  m.def(
      "cases", [] { return CaseNames(); }, "the analytic case names");
  m.def("critical", &Critical, py::arg("scene"), py::arg("elements") = py::none(),
        py::arg("solver") = py::none(), "critical load factor (the JSON of `critical --json`)");
  m.def("verify", &VerifyPy, py::arg("scene"), py::arg("elements") = py::none(),
        py::arg("kinematics") = py::none(), py::arg("extrapolate") = false,
        py::arg("amplitude") = 0.0, py::arg("solver") = py::none(),
        "verify a scene by a manufactured solution (the JSON of `jointbench verify --json`)");
  m.def("path", &Path, py::arg("scene"), py::arg("to"), py::arg("steps"),
        py::arg("elements") = py::none(), py::arg("imperfection") = 0.0,
        py::arg("solver") = py::none(),
        "load stepping from 0 to `to`: one dict per step, the columns of `path --csv`");
  m.def("run_suite", &RunSuitePy, py::arg("suite") = py::none(), py::arg("out") = "results/run",
        py::arg("quick") = false, py::arg("jobs") = 1, py::arg("resume") = false,
        py::arg("plugins") = std::vector<std::string>{},
        "run a suite (None: the default one) into `out` (runs.csv, run.json, summary.txt, "
        "summary.json); returns its rows");
}
