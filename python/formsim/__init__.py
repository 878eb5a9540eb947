"""formsim from Python: formation control of rotorcraft with biased velocity commands.

The same simulation as the ``formsim`` program (the C++ core, through pybind11), with numpy in
and out:

>>> import formsim
>>> run = formsim.run(formsim.load_scenario())          # the report's scenario, kinematic plant
>>> run.summary["pair_distances_final_m"]                 # the triangle's sides, m
>>> run.timeseries["p_north_1"]                           # a float64 numpy array, one per row

Conventions (as in the CLI's outputs):

- Horizontal vectors are ``[north, east]`` pairs (``_ne`` in names); arrays of a team are N x 2
  with column 0 North and column 1 East. Units are in the names: ``_m`` (metres), ``_mps`` (m/s),
  ``_s`` (seconds).
- Vehicle ids are 1..N in file order (row i of an N x 2 array is vehicle i + 1); graph edges are
  ``(tail, head)`` by id and a displacement is head minus tail.
- Time ``t`` is simulated seconds from the start of the run; one outer step is ``dt_s``.

Entry points: :func:`load_scenario`, :class:`Scenario`, :func:`run`, :class:`Run`,
:class:`Simulation`, :class:`ScenarioError`. A custom formation law is a callable
``formation_law(t, positions, engaged) -> u``, or ``formation_law(t, positions, engaged, *,
reference) -> u`` to be handed the moving reference too (see :func:`run`).
"""

from __future__ import annotations

import inspect
import math
import os
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _formsim
from ._formsim import ScenarioError

__all__ = ["load_scenario", "Scenario", "run", "Run", "Simulation", "ScenarioError", "PLANTS",
           "LAWS", "data_dir"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
PathArg = Union[str, "os.PathLike[str]"]
#: law(t_s, positions_ne_m (N x 2), engaged (N,)) -> u_formation_ne_mps (N x 2); a law with a
#: parameter named ``reference`` (or ``**kwargs``) also gets reference=(r_ne_m, v_r_ne_mps).
FormationLaw = Callable[..., Any]

#: The plants a scenario can fly on (``formsim run --plant``).
PLANTS: Tuple[str, ...] = tuple(_formsim._plant_names())
#: The formation laws `controller.law` names (docs/formation-laws.md).
LAWS: Tuple[str, ...] = ("displacement", "distance", "bearing")


def _takes_reference(law: Callable[..., Any]) -> bool:
    """Whether ``law`` accepts the keyword ``reference`` (a parameter of that name that is not
    positional-only, or ``**kwargs``); a callable whose signature Python cannot read does not."""
    try:
        parameters = inspect.signature(law).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.kind == inspect.Parameter.VAR_KEYWORD or
               (p.name == "reference" and p.kind != inspect.Parameter.POSITIONAL_ONLY)
               for p in parameters)


def data_dir() -> str:
    """Where formsim reads its models/ and plot scripts (``formsim --version`` prints the same):
    ``$FORMSIM_DATA_DIR``, else the data installed with this package, else the source tree."""
    return _formsim.data_dir()


def _yaml_value(value: Any, key: str) -> str:
    """A Python value as the YAML text of a ``--set KEY=VALUE`` override."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)  # the shortest text that reads back as the same double
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v, key) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(v, key)}" for k, v in value.items()) + "}"
    raise TypeError(f"override {key!r}: cannot express a {type(value).__name__} in YAML")


def _override_options(overrides: Optional[Dict[str, Any]]) -> List[str]:
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise TypeError("overrides must be a dict of --set keys to values, e.g. {'controller.gain': 0.03}")
    options = []
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise TypeError(f"override key {key!r}: must be a str such as 'controller.gain'")
        options.append(f"{key}={_yaml_value(value, key)}")
    return options


class Scenario:
    """A validated scenario: what ``formsim run`` flies (read-only; change it with
    :meth:`with_overrides`).

    Attributes:
        name (str): the run name (used in folder names and titles).
        vehicle_count (int): N, the number of vehicles (ids 1..N).
        edges (list[tuple[int, int]]): the graph's edges ``(tail, head)``, vehicle ids 1..N.
        displacements_ne_m (numpy.ndarray): E x 2, the desired displacement of each edge,
            head minus tail, [North, East] in m.
        initial_positions_ne_m (numpy.ndarray): N x 2, [North, East] in m.
        controller_gain (float): k of the consensus law u = -k B (B^T p - delta), in 1/s.
        duration_s (float): the run's length, s.
        dt_s (float): the outer-loop step (filter, engagement, formation law, logging), s.
        step_count (int): outer steps of a run, round(duration_s / dt_s).
        path (str | None): the file it was read from (None: the built-in report scenario).
        overrides (dict): the overrides applied to that file, in order.
    """

    def __init__(self, _cpp: Any, _path: Optional[str], _overrides: Dict[str, Any]) -> None:
        self._cpp = _cpp
        self._path = _path
        self._overrides = dict(_overrides)

    @property
    def name(self) -> str:
        return self._cpp.name

    @property
    def vehicle_count(self) -> int:
        return self._cpp.vehicle_count

    @property
    def edges(self) -> List[Tuple[int, int]]:
        return [tuple(e) for e in self._cpp.edges]

    @property
    def displacements_ne_m(self) -> FloatArray:
        return self._cpp.displacements_ne_m

    @property
    def initial_positions_ne_m(self) -> FloatArray:
        return self._cpp.initial_positions_ne_m

    @property
    def controller_gain(self) -> float:
        return self._cpp.controller_gain

    @property
    def duration_s(self) -> float:
        return self._cpp.duration_s

    @property
    def dt_s(self) -> float:
        return self._cpp.dt_s

    @property
    def step_count(self) -> int:
        return self._cpp.step_count

    @property
    def path(self) -> Optional[str]:
        return self._path

    @property
    def overrides(self) -> Dict[str, Any]:
        return dict(self._overrides)

    def to_yaml(self) -> str:
        """The scenario as YAML with every key explicit (``scenario.resolved.yaml``): reading it
        back gives the same scenario."""
        return self._cpp.to_yaml()

    def with_overrides(self, overrides: Optional[Dict[str, Any]]) -> Scenario:
        """A new Scenario: this one's file (or the built-in scenario) read again with this one's
        overrides followed by ``overrides`` (a dict of ``--set`` keys to Python values, e.g.
        ``{"controller.gain": 0.03, "vehicles[1].bias_ne_mps": [0.2, 0]}``; ``None`` removes a
        key). Raises :class:`ScenarioError` naming the override for a bad value."""
        merged = dict(self._overrides)
        merged.update(overrides or {})
        return load_scenario(self._path, merged)

    def _for_plant(self, plant: str) -> Any:
        # The CLI checks a scenario against the plant it is about to fly on (its dt_s against the
        # dynamic plant's physics step): read it again with that plant's rules, so that an error
        # points at the line as the CLI's does.
        if not isinstance(plant, str) or plant not in PLANTS:
            raise ValueError(f"plant {plant!r}: expected one of {', '.join(PLANTS)}")
        return _formsim._load(self._path, _override_options(self._overrides), [plant])

    def __repr__(self) -> str:
        src = self._path or "<built-in report scenario>"
        return (f"<formsim.Scenario {self.name!r} from {src}: {self.vehicle_count} vehicles, "
                f"{len(self.edges)} edges, {self.duration_s} s at dt {self.dt_s} s>")


def load_scenario(path: Optional[PathArg] = None,
                  overrides: Optional[Dict[str, Any]] = None) -> Scenario:
    """Reads and validates a scenario, as ``formsim validate`` does.

    Args:
        path: a scenario YAML file; None gives the built-in report scenario (report-triangle:
            three vehicles, path graph 1-3-2, equilateral triangle of side 4 m, k = 0.015 1/s,
            400 s at dt 0.01 s).
        overrides: a dict of ``--set`` keys to Python values, e.g. ``{"controller.gain": 0.03,
            "vehicles[1].bias_ne_mps": [0.2, 0]}`` (lists for [North, East] pairs; None removes
            a key). They go through the same validation as the CLI's ``--set``.

    Returns:
        Scenario

    Raises:
        ScenarioError: a bad file or override, with the CLI's message and .file, .line, .column,
            .key.
    """
    if path is not None:
        path = os.fspath(path)
    return Scenario(_formsim._load(path, _override_options(overrides), []), path, overrides or {})


def _read_timeseries(out_dir: str) -> Dict[str, FloatArray]:
    names, table = _formsim._read_timeseries(os.path.join(out_dir, "timeseries.csv"))
    return {name: np.ascontiguousarray(table[:, j]) for j, name in enumerate(names)}


class Run:
    """The result of a run (of :func:`run` or :meth:`Simulation.finish`).

    Attributes:
        summary (dict): the run's summary, the object ``summary.json`` holds (see docs/outputs.md
            for its keys, e.g. ``pair_distances_final_m``, ``edge_errors_final_m``,
            ``vehicles[i]["engage_time_s"]``), built in C++. Without ``out`` nothing was written
            and it has no ``files`` key.
        status (str): "completed", "interrupted" or "diverged".
        message (str): why a run diverged or was interrupted ("" if it completed).
        timeseries (dict[str, numpy.ndarray]): the rows of ``timeseries.csv``, column name ->
            float64 array (one value per logged row; an empty cell, e.g. ``bias_rate_i`` before
            it is known, is NaN). Without ``out`` they come straight from the recorder in memory
            (the same numbers as the file's, which holds each one's shortest round-trip decimal).
            Columns: ``t_s``; per vehicle i ``p_north_i``, ``p_east_i`` (true position, m),
            ``bhat_north_i``, ``bhat_east_i`` (bias estimate, m/s), ``u_north_i``, ``u_east_i``
            (command sent, m/s), ``engaged_i`` (0/1); ``V`` (m^2); ``d_i_j`` (pair distances, m);
            ``vref_*``, ``bias_rate_i``, ``b_north_i``, ``b_east_i``, ``enorm_j`` and the plant's
            columns.
        out_dir (str | None): the run folder, when one was asked for (``out=``).
        figures (list[str]): the PNG figures written (``plots=True``).
        warning (str | None): a non-fatal problem (a figure that failed, say).
        contact_warning (str | None): pairs closer than the airframe span.
    """

    summary: Dict[str, Any]
    status: str
    message: str
    timeseries: Dict[str, FloatArray]
    out_dir: Optional[str]
    figures: List[str]
    warning: Optional[str]
    contact_warning: Optional[str]

    def __init__(self, result: Dict[str, Any], timeseries: Dict[str, FloatArray]) -> None:
        self.summary = result["summary"]
        self.status = result["status"]
        self.message = result["message"]
        self.timeseries = timeseries
        self.out_dir = result["out_dir"]
        self.figures = list(result["figures"])
        self.warning = result["warning"]
        self.contact_warning = result["contact_warning"]

    def __repr__(self) -> str:
        return (f"<formsim.Run {self.status}: {self.summary.get('sim_time_s')} s on the "
                f"{self.summary.get('plant')} plant>")


class Simulation:
    """A run stepped from Python: look at the team between steps, render it, finish it.

    ``Simulation(scenario, *, plant="kinematic", formation_law=None, out=None, plots=False,
    force=False, video=None, law=None)`` (options as for :func:`run`) resets the team and takes step 0
    (t = 0). Each :meth:`step` is one outer step of ``scenario.dt_s`` s: the plant moves under the
    commands of the previous step, then the team measures, fuses, applies the engagement rule and
    forms its commands. :meth:`finish` ends the run (as "interrupted" if it had not reached
    ``duration_s``) and returns a :class:`Run`; with ``out`` its folder is the CLI's, without it
    nothing is written.

    As a context manager (``with formsim.Simulation(scenario) as sim:``) it is closed on leaving
    the block: :meth:`close` releases the plant (MuJoCo's model and data), the recorders and the
    renderer's OpenGL context at once, without waiting for the garbage collector. A run not
    finished by then writes nothing more (with ``out``, its folder gets no summary.json).

    Attributes (of the current step):
        t (float): simulated time, s.
        step_index (int): outer steps taken.
        done (bool): the run has ended (its last step reached, or it diverged).
        positions (numpy.ndarray): N x 2, the positions the vehicles measured, [North, East] m
            (the true ones plus the scenario's measurement noise).
        true_positions (numpy.ndarray): N x 2, the plant's positions, [North, East] m.
        bias_estimates (numpy.ndarray): N x 2, each vehicle's filter estimate of its bias, m/s.
        true_biases (numpy.ndarray): N x 2, the true biases, m/s.
        commands (numpy.ndarray): N x 2, u_sent (after bias compensation), m/s.
        engaged (numpy.ndarray): N booleans, formation control engaged.
        status (str): "running", or how the run ended.
    """

    scenario: Scenario
    plant: str

    def __init__(self, scenario: Scenario, *, plant: str = "kinematic",
                 formation_law: Optional[FormationLaw] = None, out: Optional[PathArg] = None,
                 plots: bool = False, force: bool = False,
                 video: Optional[PathArg] = None, law: Optional[str] = None) -> None:
        self._session = None
        if not isinstance(scenario, Scenario):
            raise TypeError("scenario must be a formsim.Scenario (formsim.load_scenario())")
        if law is not None:
            if law not in LAWS:
                raise ValueError(f"law {law!r}: expected one of {', '.join(LAWS)}")
            scenario = scenario.with_overrides({"controller.law": law})
        if formation_law is not None and not callable(formation_law):
            raise TypeError("formation_law must be a callable law(t, positions, engaged) -> N x 2")
        if plots and out is None:
            raise ValueError("plots=True needs out= (the folder the figures go to)")
        cpp = scenario._for_plant(plant)
        self.scenario = scenario
        self.plant = plant
        self._session = _formsim._Session(cpp, plant, None if out is None else os.fspath(out),
                                          bool(force), bool(plots),
                                          None if video is None else os.fspath(video),
                                          formation_law,
                                          formation_law is not None and
                                          _takes_reference(formation_law))

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def close(self) -> None:
        """Releases the run's resources now (plant, recorders, renderer); safe to call twice.
        Afterwards every method and attribute of the current step raises RuntimeError."""
        if self._session is not None:
            self._session.close()

    def step(self, n: int = 1) -> int:
        """Takes up to ``n`` outer steps (fewer when the run ends); returns how many it took.
        Releases the GIL while it runs. Ctrl-C raises KeyboardInterrupt and leaves the simulation
        where it was (step() or finish() may follow)."""
        n = int(n)
        if n < 0:
            raise ValueError("n must be >= 0")
        return self._session.advance(n)

    def run_to_end(self) -> int:
        """Steps until the run ends; returns the steps taken."""
        return self._session.advance(-1)

    @property
    def t(self) -> float:
        """Simulated time of the current step, s."""
        return self._session.t_s

    @property
    def step_index(self) -> int:
        """Outer steps taken."""
        return self._session.step

    @property
    def done(self) -> bool:
        """True once the run has ended."""
        return self._session.ended

    @property
    def status(self) -> str:
        """"running", or how the run ended."""
        return self._session.status

    @property
    def positions(self) -> FloatArray:
        """N x 2 measured positions [North, East], m."""
        return self._session.positions

    @property
    def true_positions(self) -> FloatArray:
        """N x 2 true (plant) positions [North, East], m."""
        return self._session.true_positions

    @property
    def bias_estimates(self) -> FloatArray:
        """N x 2 bias estimates [North, East], m/s."""
        return self._session.bias_estimates

    @property
    def true_biases(self) -> FloatArray:
        """N x 2 true biases [North, East], m/s."""
        return self._session.true_biases

    @property
    def commands(self) -> FloatArray:
        """N x 2 commands sent (after bias compensation) [North, East], m/s."""
        return self._session.u_sent

    @property
    def engaged(self) -> BoolArray:
        """N booleans: formation control engaged."""
        return self._session.engaged

    def render(self, camera: str = "top",
               size: Tuple[int, int] = (640, 480)) -> npt.NDArray[np.uint8]:
        """An image of the current state, drawn by the video's renderer (off-screen OpenGL):
        airframes, graph edges coloured by their error, the desired formation, the text overlay;
        the trails and the live plots accumulate over the frames rendered so far (as in a video).

        Args:
            camera: "top" (North up, East right), "chase" or a camera of the MuJoCo scene.
            size: (width, height) in pixels.

        Returns:
            numpy.ndarray of shape (height, width, 3), dtype uint8, RGB, row 0 at the top.
        """
        width, height = (int(v) for v in size)
        return self._session.render(str(camera), width, height)

    def finish(self) -> Run:
        """Ends the run (status "interrupted" if it had not reached duration_s), writes its folder
        with ``out`` (scenario.resolved.yaml, timeseries.csv, figures if asked for,
        summary.json) and returns the :class:`Run`."""
        result = self._session.finish()
        if result["timeseries"] is not None:
            timeseries = result["timeseries"]
        else:
            timeseries = _read_timeseries(result["out_dir"])
        return Run(result, timeseries)


def run(scenario: Scenario, *, plant: str = "kinematic", out: Optional[PathArg] = None,
        plots: bool = False, video: Optional[PathArg] = None,
        formation_law: Optional[FormationLaw] = None, force: bool = False,
        law: Optional[str] = None) -> Run:
    """Flies a scenario to its end, as ``formsim run`` does, and returns a :class:`Run`.

    Args:
        scenario: a :class:`Scenario` (from :func:`load_scenario`).
        plant: "kinematic" (the report's model p' = u + b), "lagged" (first-order velocity lag)
            or "dynamic" (rigid-body quadrotors in MuJoCo).
        out: a run folder to write, the same folder the CLI writes (``--out``): it must not exist
            or be empty, unless ``force``. None: no file is written; the timeseries and the
            summary are kept in memory.
        plots: write the six PNG figures into ``out`` (matplotlib; a second or two; needs
            ``out``).
        video: an MP4 file to write (``--video``; needs ffmpeg).
        formation_law: None for the report's consensus law, or a callable
            ``formation_law(t, positions, engaged) -> u`` called once per outer step, with t in s,
            ``positions`` the N x 2 measured positions [North, East] in m and ``engaged`` N
            booleans; it returns u_formation, N x 2 in m/s [North, East], which replaces the
            consensus command -k B (B^T p - delta). The engagement rule, bias compensation and
            the plant stay as they are: vehicles not yet engaged still get zero. A wrong shape
            or a non-finite value raises ValueError naming the step; an exception in the law
            propagates (the folder then has no summary.json). A law with a parameter named
            ``reference`` (or ``**kwargs``) is also called with ``reference=``: with
            ``formation.motion``, the tuple ``(r, v_r)`` of this step's reference position
            (the centroid's path, m) and velocity (m/s), each a numpy array [North, East] of
            shape (2,), r staying at its start and v_r zero until every vehicle has engaged;
            None without motion. A law of three arguments is called as before.
        force: reuse a non-empty ``out`` folder (``--force``).
        law: None flies the scenario's ``controller.law``; "displacement", "distance" or
            "bearing" flies that law instead, as ``--set controller.law=...`` would (a graph that
            is not rigid for it raises ScenarioError naming the edges it lacks).

    Every option after the scenario is keyword-only. The loop runs without the GIL (a Python law
    takes it for each call). Ctrl-C raises KeyboardInterrupt; with ``out`` the folder is written
    first, with status "interrupted".

    Raises:
        ScenarioError: the scenario breaks the plant's rules (dt_s on the dynamic plant).
        ValueError: a bad plant, folder or video option (the CLI's message).
    """
    with Simulation(scenario, plant=plant, formation_law=formation_law, out=out, plots=plots,
                    force=force, video=video, law=law) as sim:
        try:
            sim.run_to_end()
        except KeyboardInterrupt:
            sim.finish()  # the folder ends as "interrupted", as the CLI's does
            raise
        return sim.finish()
