# SPDX-License-Identifier: MIT
# Type stub of the compiled module `jointbench` (bench/python/module.cc), installed beside it.
# Units are those of the scene: forces F, lengths L, moments F L, angles in radians; energies
# F L. tests/python/test_module.py checks that this stub and the module declare the same names
# and parameters.
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy

__version__: str   # the project version of the C++ core, as `jointbench --version`
__revision__: str  # the git commit it was built from ("unknown" outside a checkout)


class SceneError(ValueError):
    """A scene or suite error: "FILE:LINE: key 'x': what is wrong, expected what"."""


class PluginError(ValueError):
    """A plug-in that cannot be loaded: "plug-in PATH: why"."""


class Scene:
    """An immutable scene (docs/scenes.md)."""
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def beams(self) -> List[str]:
        """The beam ids, in chain order."""
    @property
    def elements(self) -> List[int]:
        """The element count of each beam."""
    @property
    def num_joints(self) -> int: ...


class Result:
    """A solved scene; to_dict() is the JSON of `jointbench solve --json`."""
    @property
    def converged(self) -> bool: ...
    @property
    def status(self) -> str:
        """converged, max_iterations, max_time, failed, invalid_input or interrupted."""
    @property
    def message(self) -> str: ...
    @property
    def residual(self) -> float:
        """The convergence measure at the final state (dimensionless)."""
    @property
    def iterations(self) -> int: ...
    @property
    def wall_seconds(self) -> float: ...
    @property
    def energy(self) -> float:
        """J_0 at the final state, F L."""
    @property
    def stable(self) -> Optional[bool]:
        """No negative eigenvalue of the reduced tangent; None when the inertia is unknown."""
    def tip_position(self, beam: int = -1) -> numpy.ndarray:
        """The tip of a beam (negative: from the end), L, shape (3,)."""
    def nodes(self, beam: int = 0) -> numpy.ndarray:
        """Node positions of a beam, L, shape (N+1, 3)."""
    def directors(self, beam: int = 0) -> numpy.ndarray:
        """Directors d1, d2, d3 as rows at each node of a beam, shape (N+1, 3, 3)."""
    def to_dict(self) -> Dict[str, Any]:
        """The JSON of `jointbench solve --json`, key for key."""


def load_plugin(path: str) -> None:
    """Load a plug-in PATH.so (its joint types and solvers); raises PluginError."""


def plugins() -> List[Tuple[str, str]]:
    """The loaded plug-ins: (canonical path, name), in load order."""


def load_scene(path: str, plugins: List[str] = ...) -> Scene:
    """Read a scene file (YAML) after loading `plugins`; raises SceneError, PluginError."""


def scene_from_yaml(text: str, name: str = "<string>", plugins: List[str] = ...) -> Scene:
    """A scene from YAML text; `name` labels its messages."""


def solve(scene: Scene, solver: Optional[str] = None, tolerance: Optional[float] = None,
          elements: Optional[int] = None, extrapolate: Union[bool, int] = False,
          **options: Any) -> Result:
    """Solve a scene. `options`: the solver options of solver_options() (max_iterations,
    max_seconds, escape_saddles, trust_region, metric, ...) and load_factor (dimensionless).
    `elements` overrides every beam's element count; `extrapolate` solves at N and 2N (True or
    2, order 4) or at N, 2N and 4N (3, order 6) and Richardson-extrapolates. Raises ValueError
    for bad options, TypeError for unknown ones."""


def solvers() -> List[str]:
    """The solver names."""


def solver_options() -> List[Dict[str, Any]]:
    """The solver options: name, flag, type, default, choices or min/max, doc, solvers."""


def cases() -> List[str]:
    """The analytic case names."""


def critical(scene: Scene, elements: Optional[int] = None, solver: Optional[str] = None,
             **options: Any) -> Dict[str, Any]:
    """The critical load factor (dimensionless) and buckling mode: the JSON of
    `jointbench critical --json`."""


def path(scene: Scene, to: float, steps: int, elements: Optional[int] = None,
         imperfection: float = 0.0, solver: Optional[str] = None,
         **options: Any) -> List[Dict[str, Any]]:
    """Load stepping from 0 to the load factor `to` in `steps` steps: one dict per step with
    the columns of `jointbench path --csv` (tip in L, angles in rad)."""


def verify(scene: Scene, elements: Optional[List[int]] = None, kinematics: Optional[str] = None,
           extrapolate: Union[bool, int] = False, amplitude: float = 0.0,
           solver: Optional[str] = None, **options: Any) -> Dict[str, Any]:
    """Verify the scene by a manufactured solution on the meshes `elements` (per beam; default
    8, 16, 32, 64, and 2, 4, 8, 16 with `extrapolate=3`): errors of the nodal positions (/ L),
    rotations (rad) and joint coordinates, their orders, and `passed` (every order within 10 %
    of 2, 4 with `extrapolate=True`, 6 with `extrapolate=3`); the JSON of `jointbench verify
    --json`. `amplitude`: the manufactured bending, rad; 0 or less: the bending the scene's own
    loads induce, clamped to [0.15, 0.3] (`amplitude_source` in the result says which)."""


def run_suite(suite: Optional[str] = None, out: str = "results/run", quick: bool = False,
              jobs: int = 1, resume: bool = False, plugins: List[str] = ...) -> Dict[str, Any]:
    """Run a suite file (None: the built-in default suite) into `out` (runs.csv, run.json,
    summary.txt, summary.json); returns its rows."""
