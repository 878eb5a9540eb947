// formsim._formsim: the C++ side of the Python API, a thin adapter over the app layer.
//
// Everything a run does goes through the same code as `formsim run`: the scenario loader (with
// the CLI's checks), app::RunSession (plant, folder, scenario.resolved.yaml, timeseries.csv,
// figures, summary.json; or, without a folder, the timeseries and the summary in memory) and
// sim::Simulation, stepped in pieces. The Python package
// (python/formsim/__init__.py) wraps these classes in the documented API; this file only converts
// between numpy/Python objects and the C++ types, releases the GIL around the loop and watches
// for Ctrl-C.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "formsim/app/data_dir.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/app/run.hpp"
#include "formsim/app/video.hpp"
#include "formsim/app/video_recorder.hpp"
#include "formsim/core/law_stage.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/sim/simulation.hpp"

namespace py = pybind11;

namespace formsim {
namespace {

// The ScenarioError class (a subclass of ValueError), created at import.
PyObject* g_scenario_error = nullptr;

/// The scenario as the CLI would load it for @p plants (ScenarioContextFor: installed airframes
/// and those plants' rules), from @p path or the built-in report scenario.
Scenario Load(const std::optional<std::string>& path, const std::vector<std::string>& overrides,
              const std::vector<std::string>& plants) {
  const ScenarioContext context = ScenarioContextFor(plants);
  try {
    return path ? LoadScenarioFile(*path, overrides, context)
                : LoadBuiltInScenario(overrides, context);
  } catch (ScenarioLoadError& e) {
    // A file-level problem (a folder, too big, unreadable) names the file but no line.
    if (path && e.where().file.empty() && e.where().option.empty()) {
      ScenarioErrorLocation where = e.where();
      where.file = *path;
      throw ScenarioLoadError(e.what(), where);
    }
    throw;
  }
}

py::array_t<double> ToNumpy(const TeamMatrix& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(2)});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    r(i, 0) = m(i, 0);
    r(i, 1) = m(i, 1);
  }
  return a;
}

/// A column of doubles as a 1-D float64 array that owns it (no copy).
py::array_t<double> ToNumpy(std::vector<double>&& column) {
  auto* owned = new std::vector<double>(std::move(column));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)},
                             owned->data(), owner);
}

/// A JSON value as the Python object json.loads would make of its text: objects as dicts (in
/// the text's key order), arrays as lists, a non-finite number as None (the text's null).
py::object ToPython(const nlohmann::json& j) {
  using Type = nlohmann::json::value_t;
  switch (j.type()) {
    case Type::boolean: return py::bool_(j.get<bool>());
    case Type::number_integer: return py::int_(j.get<std::int64_t>());
    case Type::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case Type::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case Type::string: return py::str(j.get_ref<const std::string&>());
    case Type::array: {
      py::list list;
      for (const nlohmann::json& e : j) list.append(ToPython(e));
      return std::move(list);
    }
    case Type::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = ToPython(value);
      return std::move(dict);
    }
    default: return py::none();  // null (and the binary and discarded kinds, never in a summary)
  }
}

/// What the Python formation law hands back to the loop besides its command.
struct LawState {
  std::atomic<bool> stop{false};             ///< set by Ctrl-C (in the law or between chunks)
  std::optional<py::error_already_set> interrupt;  ///< the KeyboardInterrupt to raise
  /// The simulation whose team calls the law (its motion's reference is read at each call).
  const Simulation* simulation = nullptr;
};

/// The `reference` a law that takes one gets: (r, v_r), each a (2,) array [North, East] in m and
/// m/s, of this step (FormationLawStage, which has formed them before the law is called: r(0)
/// and a zero velocity before every vehicle has engaged); None without formation.motion.
py::object ReferenceOf(const LawState& state) {
  const FormationLawStage* stage =
      state.simulation ? state.simulation->team().law_stage() : nullptr;
  if (stage == nullptr || !stage->motion()) return py::none();
  auto vector = [](const Vector2d& v) {
    py::array_t<double> a(2);
    auto w = a.mutable_unchecked<1>();
    w(0) = v.x();
    w(1) = v.y();
    return a;
  };
  return py::make_tuple(vector(stage->reference_position_ne_m()),
                        vector(stage->reference_velocity_ne_mps()));
}

/// A Python callable law(t, positions, engaged) -> N x 2 as a core FormationLaw, called with
/// reference=ReferenceOf(...) as a keyword too when @p with_reference. Each call takes the GIL
/// (the loop runs without it).
FormationLaw PythonLaw(py::function law, std::shared_ptr<LawState> state, bool with_reference) {
  return [law = std::move(law), state, with_reference](long step, double t_s, const TeamMatrix& y,
                                                       const std::vector<bool>& engaged,
                                                       TeamMatrix& u) {
    py::gil_scoped_acquire gil;
    const py::ssize_t n = static_cast<py::ssize_t>(y.rows());
    py::array_t<double> positions = ToNumpy(y);
    py::array_t<bool> flags(n);
    auto f = flags.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) f(i) = engaged[static_cast<size_t>(i)];
    py::object result;
    try {
      result = with_reference ? law(t_s, positions, flags, py::arg("reference") = ReferenceOf(*state))
                              : law(t_s, positions, flags);
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) {
        // Ctrl-C while the law ran: end the run at this step as the CLI does (this step keeps
        // the consensus command it was handed; it is never applied).
        state->interrupt = e;
        state->stop = true;
        return;
      }
      throw;
    }
    const std::string where = "formation_law at step " + std::to_string(step) + " (t = " +
                              std::to_string(t_s) + " s)";
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
    } catch (py::error_already_set&) {
      a = {};
    }
    if (!a) {
      PyErr_Clear();
      throw py::value_error(where + ": returned " +
                            std::string(py::str(py::type::handle_of(result).attr("__name__"))) +
                            ", expected an array of shape (" + std::to_string(n) + ", 2)");
    }
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 2) {
      std::string shape = "(";
      for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
      shape += a.ndim() == 1 ? ",)" : ")";
      throw py::value_error(where + ": returned an array of shape " + shape + ", expected (" +
                            std::to_string(n) + ", 2)");
    }
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      if (!std::isfinite(r(i, 0)) || !std::isfinite(r(i, 1))) {
        throw py::value_error(where + ": non-finite command for vehicle " + std::to_string(i + 1) +
                              " (" + std::to_string(r(i, 0)) + ", " + std::to_string(r(i, 1)) + ")");
      }
      u(i, 0) = r(i, 0);
      u(i, 1) = r(i, 1);
    }
  };
}

/// One run (RunSession) driven from Python.
class Session {
 public:
  /// Without @p out_dir the run writes no folder: the timeseries and the summary stay in memory.
  Session(const Scenario& scenario, const std::string& plant,
          const std::optional<std::string>& out_dir, bool force, bool plots,
          std::optional<std::string> video, std::optional<py::function> law, bool law_reference)
      : scenario_(scenario), plant_(plant), state_(std::make_shared<LawState>()) {
    RunRequest request;
    request.plant = plant;
    request.out_dir = out_dir;
    request.in_memory = !out_dir.has_value();
    request.force = force;
    request.plots = plots;
    request.video.video_path = std::move(video);
    if (law) request.formation_law = PythonLaw(std::move(*law), state_, law_reference);
    session_ = std::make_unique<RunSession>(scenario_, request);
    state_->simulation = &session_->simulation();
    session_->simulation().Start();
  }

  /// Takes up to @p max_steps plant steps (< 0: to the end) without the GIL, checking for Ctrl-C
  /// about every 20 ms. @returns the steps taken. Raises KeyboardInterrupt (the run stays open).
  long Advance(long max_steps) {
    CheckUsable();
    Simulation& sim = session_->simulation();
    if (max_steps < 0) max_steps = std::numeric_limits<long>::max();
    long taken = 0;
    {
      py::gil_scoped_release nogil;
      auto last_check = std::chrono::steady_clock::now();
      constexpr long kChunk = 256;
      try {
        while (taken < max_steps && !sim.ended() && !state_->stop) {
          taken += sim.Advance(std::min(kChunk, max_steps - taken), &state_->stop);
          const auto now = std::chrono::steady_clock::now();
          if (now - last_check > std::chrono::milliseconds(20)) {
            last_check = now;
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {
              state_->interrupt = py::error_already_set();
              state_->stop = true;
            }
          }
        }
      } catch (...) {
        broken_ = true;  // an exception out of the loop (the law's) leaves the step half done
        throw;
      }
    }
    if (state_->stop) {
      state_->stop = false;
      if (state_->interrupt) {
        py::error_already_set e = *state_->interrupt;
        state_->interrupt.reset();
        interrupted_ = true;
        throw e;
      }
    }
    return taken;
  }

  /// Ends the run and writes the folder (if any); returns the parts of RunResult the package
  /// needs: the summary as a dict, and for an in-memory run the timeseries as a dict of arrays.
  py::dict Finish() {
    CheckUsable();
    std::atomic<bool> stopping{interrupted_};
    RunResult result;
    {
      py::gil_scoped_release nogil;  // the figures take a second or two
      result = session_->Finish(&stopping);
    }
    finished_ = true;
    py::dict d;
    d["out_dir"] = result.table ? py::object(py::none()) : py::object(py::str(result.out_dir));
    d["status"] = ToString(result.outcome.status);
    d["message"] = result.outcome.message;
    d["summary"] = ToPython(result.summary);
    py::object timeseries = py::none();
    if (result.table) {
      py::dict columns;
      std::vector<std::vector<double>>& values = result.table->columns();
      for (size_t j = 0; j < values.size(); ++j) {
        columns[py::str(result.table->names()[j])] = ToNumpy(std::move(values[j]));
      }
      timeseries = std::move(columns);
    }
    d["timeseries"] = timeseries;
    d["warning"] = result.warning ? py::object(py::str(*result.warning)) : py::none();
    d["contact_warning"] =
        result.contact_warning ? py::object(py::str(*result.contact_warning)) : py::none();
    d["figures"] = result.figures;
    return d;
  }

  py::array Render(const std::string& camera, int width, int height) {
    CheckUsable();
    const std::string key = camera + "@" + std::to_string(width) + "x" + std::to_string(height);
    if (!renderer_ || renderer_key_ != key) {
      VideoRequest request;
      request.camera = camera;
      request.width = width;
      request.height = height;
      if (!models_) models_ = std::make_unique<ModelFiles>(DataDir() + "/models", scenario_.dynamic.airframe);
      TeamRendererConfig config = VideoRendererConfig(scenario_, plant_, request, *models_);
      try {
        renderer_ = std::make_unique<TeamRenderer>(config);
      } catch (const std::invalid_argument& e) {
        throw UsageError("camera " + camera + ": " + e.what());
      }
      renderer_key_ = key;
      sweep_ = SeparationTracker();
    }
    FillTeamFrame(session_->simulation().view(), renderer_->config(), sweep_, frame_);
    RgbImage image;
    renderer_->Render(frame_, image);
    py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(image.height),
                                   static_cast<py::ssize_t>(image.width), static_cast<py::ssize_t>(3)});
    std::copy(image.rgb.begin(), image.rgb.end(), out.mutable_data());
    return std::move(out);
  }

  /// Releases the run (plant, recorders, renderer, the OpenGL context) without writing more;
  /// the simulation can no longer be used. Safe to call again.
  void Close() {
    renderer_.reset();
    models_.reset();
    session_.reset();
    closed_ = true;
  }

  const Simulation& sim() const {
    CheckUsable();
    return session_->simulation();
  }
  double t_s() const { return sim().t_s(); }
  long step() const { return sim().step(); }
  bool ended() const { return sim().ended(); }
  py::array_t<double> positions() const { return ToNumpy(sim().view().measured_positions_ne_m); }
  py::array_t<double> true_positions() const { return ToNumpy(sim().plant().positions_ne_m()); }
  py::array_t<double> bias_estimates() const { return ToNumpy(sim().team().bias_estimates_ne_mps()); }
  py::array_t<double> true_biases() const { return ToNumpy(sim().view().true_biases_ne_mps); }
  py::array_t<double> u_sent() const { return ToNumpy(sim().team().u_sent_ne_mps()); }
  py::array_t<bool> engaged() const {
    const int n = sim().team().vehicle_count();
    py::array_t<bool> a(n);
    for (int i = 0; i < n; ++i) a.mutable_at(i) = sim().team().engaged(i);
    return a;
  }
  std::string status() const {
    return sim().ended() ? ToString(sim().outcome().status) : std::string("running");
  }
  std::optional<std::string> out_dir() const {
    CheckUsable();
    return session_->out_dir().empty() ? std::nullopt : std::optional<std::string>(session_->out_dir());
  }

 private:
  void CheckUsable() const {
    if (closed_) throw std::runtime_error("this simulation is closed");
    if (broken_) {
      throw std::runtime_error("this simulation stopped on an exception and cannot go on");
    }
    if (finished_) throw std::runtime_error("this simulation is finished (finish() was called)");
  }

  Scenario scenario_;
  std::string plant_;
  std::shared_ptr<LawState> state_;
  std::unique_ptr<RunSession> session_;
  bool broken_ = false;
  bool finished_ = false;
  bool interrupted_ = false;
  bool closed_ = false;
  // Simulation.render's renderer, built for the camera and size asked for last.
  std::unique_ptr<ModelFiles> models_;
  std::unique_ptr<TeamRenderer> renderer_;
  std::string renderer_key_;
  SeparationTracker sweep_;
  TeamFrame frame_;
};

/// timeseries.csv as (column names, rows x columns float64); an empty cell is NaN. Parsed with
/// std::from_chars, the inverse of the writer's std::to_chars: every value comes back exactly.
std::pair<std::vector<std::string>, py::array_t<double>> ReadTimeseries(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  }
  std::vector<double> values;
  long rows = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    size_t cells = 0;
    const char* p = line.data();
    const char* end = p + line.size();
    while (true) {
      const char* comma = std::find(p, end, ',');
      double v = nan;
      if (comma != p) {
        const auto r = std::from_chars(p, comma, v);
        if (r.ec != std::errc() || r.ptr != comma) {
          throw std::runtime_error(path + ": row " + std::to_string(rows + 1) + ": bad number '" +
                                   std::string(p, comma) + "'");
        }
      }
      values.push_back(v);
      ++cells;
      if (comma == end) break;
      p = comma + 1;
    }
    if (cells != names.size()) {
      throw std::runtime_error(path + ": row " + std::to_string(rows + 1) + " has " +
                               std::to_string(cells) + " cells, the header " +
                               std::to_string(names.size()));
    }
    ++rows;
  }
  py::array_t<double> table({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(names.size())});
  std::copy(values.begin(), values.end(), table.mutable_data());
  return {names, table};
}

}  // namespace
}  // namespace formsim

PYBIND11_MODULE(_formsim, m) {
  using namespace formsim;
  m.doc() = "C++ core of the formsim package (use the formsim package, not this module).";

  // ScenarioError(ValueError) with .file .line .column .key .option, raised for every scenario
  // input problem with the CLI's one-line message.
  g_scenario_error = PyErr_NewExceptionWithDoc(
      "formsim.ScenarioError",
      "A bad scenario (file or override): the CLI's one-line message \"FILE:LINE:COL: KEY: "
      "problem\" (or \"--set KEY=VALUE: KEY: problem\"), with the parts as attributes .file, "
      ".line, .column (1-based; None when unknown), .key (the dotted scenario key, or None) and "
      ".option (the --set KEY=VALUE blamed, or None).",
      PyExc_ValueError, nullptr);
  m.attr("ScenarioError") = py::handle(g_scenario_error);
  py::register_exception_translator([](std::exception_ptr p) {
    auto set = [](const std::string& message, const ScenarioErrorLocation& where) {
      py::object type = py::reinterpret_borrow<py::object>(g_scenario_error);
      py::object e = type(message);
      auto opt_str = [](const std::string& s) { return s.empty() ? py::object(py::none()) : py::object(py::str(s)); };
      auto opt_int = [](int v) { return v > 0 ? py::object(py::int_(v)) : py::object(py::none()); };
      e.attr("file") = opt_str(where.file);
      e.attr("line") = opt_int(where.line);
      e.attr("column") = opt_int(where.column);
      e.attr("key") = opt_str(where.key);
      e.attr("option") = opt_str(where.option);
      PyErr_SetObject(g_scenario_error, e.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioLoadError& e) {
      set(e.what(), e.where());
    } catch (const ScenarioError& e) {
      ScenarioErrorLocation where;
      where.key = e.key();
      set(e.what(), where);
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scenario>(m, "_Scenario")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("vehicle_count", [](const Scenario& s) { return static_cast<int>(s.vehicles.size()); })
      .def_property_readonly("edges", [](const Scenario& s) { return s.edges; })
      .def_property_readonly("displacements_ne_m", [](const Scenario& s) { return ToNumpy(s.displacements_ne_m); })
      .def_property_readonly("initial_positions_ne_m", [](const Scenario& s) { return ToNumpy(s.initial_positions_ne_m()); })
      .def_property_readonly("controller_gain", [](const Scenario& s) { return s.team.controller.gain_per_s; })
      .def_property_readonly("duration_s", [](const Scenario& s) { return s.duration_s; })
      .def_property_readonly("dt_s", [](const Scenario& s) { return s.dt_s; })
      .def_property_readonly("step_count", &Scenario::step_count)
      .def("to_yaml", [](const Scenario& s) { return ScenarioToYaml(s); });

  m.def("_load", &Load, py::arg("path"), py::arg("overrides"), py::arg("plants"));
  m.def("_read_timeseries", &ReadTimeseries, py::arg("path"));
  m.def("_plant_names", &PlantNames);
  m.def("data_dir", &DataDir,
        "Where formsim reads its models/ and plot scripts: $FORMSIM_DATA_DIR, else the data "
        "installed with this package, else the source tree it was built from.");

  py::class_<Session>(m, "_Session")
      .def(py::init<const Scenario&, const std::string&, const std::optional<std::string>&, bool, bool,
                    std::optional<std::string>, std::optional<py::function>, bool>(),
           py::arg("scenario"), py::arg("plant"), py::arg("out_dir"), py::arg("force"),
           py::arg("plots"), py::arg("video"), py::arg("formation_law"),
           py::arg("law_reference") = false)
      .def("advance", &Session::Advance, py::arg("max_steps"))
      .def("finish", &Session::Finish)
      .def("close", &Session::Close)
      .def("render", &Session::Render, py::arg("camera"), py::arg("width"), py::arg("height"))
      .def_property_readonly("t_s", &Session::t_s)
      .def_property_readonly("step", &Session::step)
      .def_property_readonly("ended", &Session::ended)
      .def_property_readonly("status", &Session::status)
      .def_property_readonly("out_dir", &Session::out_dir)
      .def_property_readonly("positions", &Session::positions)
      .def_property_readonly("true_positions", &Session::true_positions)
      .def_property_readonly("bias_estimates", &Session::bias_estimates)
      .def_property_readonly("true_biases", &Session::true_biases)
      .def_property_readonly("u_sent", &Session::u_sent)
      .def_property_readonly("engaged", &Session::engaged);
}
