// formsim command-line program: parses options, turns them into requests for the app layer, maps
// errors to exit statuses (2: bad input, nothing written; 3: diverged; 130/143: interrupted;
// 1: any other failure, a full disk among them).

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "formsim/app/compare.hpp"
#include "formsim/app/data_dir.hpp"
#include "formsim/app/export_model.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/app/plot.hpp"
#include "formsim/app/run.hpp"
#include "formsim/app/sweep.hpp"
#include "formsim/cli/sweep_progress.hpp"
#include "formsim/io/scenario_keys.hpp"
#include "formsim/io/scenario_loader.hpp"

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void OnSignal(int signal_number) {
  g_signal = signal_number;
  g_stop.store(true);
}

// The first SIGINT/SIGTERM asks the simulation to stop at the next step boundary and write its
// outputs; SA_RESETHAND makes a second one end the program at once (leaving only "*.partial"
// files, which never pass for results). SA_RESTART keeps file writes and waits going.
void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The scenario at @p path (else the built-in one), checked also against the airframes installed
// and the rules of the @p plants it will run on, so that those errors point at a line too.
formsim::Scenario LoadScenario(const std::optional<std::string>& path,
                               const std::vector<std::string>& overrides,
                               const std::vector<std::string>& plants) {
  const formsim::ScenarioContext context = formsim::ScenarioContextFor(plants);
  return path ? formsim::LoadScenarioFile(*path, overrides, context)
              : formsim::LoadBuiltInScenario(overrides, context);
}

// "1280x720" -> 1280, 720 (each 1 .. 100000).
bool ParseResolution(const std::string& text, int& width, int& height) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &extra) != 2) return false;
  if (w < 1 || h < 1 || w > 100000 || h > 100000) return false;
  width = w;
  height = h;
  return true;
}

int Fail(int status, const std::string& message) {
  // Messages from the plot scripts already start with "formsim plot:".
  std::cerr << (message.rfind("formsim ", 0) == 0 ? "" : "formsim: ") << message << "\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) would kill the program by SIGXFSZ at the write beyond it,
  // leaving no message and its "*.partial" files; ignored, the write fails with EFBIG instead
  // and the run ends with a message naming the file, as on a full disk (exit status 1).
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "formsim: formation control of rotorcraft with biased velocity commands.\n"
      "Runs the report's scenario (or any scenario file) on a kinematic, lagged or MuJoCo plant."};
  // The version and where the data comes from (models/, scripts/): a source tree or an install.
  app.set_version_flag("--version", std::function<std::string()>([] {
    return std::string("formsim ") + FORMSIM_VERSION + "\ndata: " + formsim::DataDir();
  }));
  app.require_subcommand(1);

  // run
  std::optional<std::string> scenario_path;
  std::vector<std::string> overrides;
  formsim::RunRequest run_request;
  bool no_plots = false;
  CLI::App* run = app.add_subcommand("run", "Run a scenario (the report's when none is named)");
  run->add_option("scenario", scenario_path, "Scenario file (YAML)");
  run->add_option("--plant", run_request.plant, "Plant: kinematic, lagged or dynamic")
      ->capture_default_str();
  run->add_option("--out", run_request.out_dir, "Run folder (default: a new one under runs/)");
  run->add_option("--set", overrides, "Override a scenario key, e.g. --set controller.gain=0.03")
      ->take_all();
  run->add_flag("--force", run_request.force, "Overwrite the run in an existing --out folder");
  run->add_flag("--no-plots", no_plots, "Do not write the PNG figures");
  formsim::VideoRequest& video = run_request.video;
  std::string resolution = "1280x720";
  run->add_option("--video", video.video_path, "Write an MP4 (H.264) of the run, through ffmpeg");
  run->add_option("--frames", video.frames_dir, "Write the video's frames as PNGs into this folder");
  run->add_option("--still", video.still_path, "Write the video's last frame as a PNG");
  run->add_option("--resolution", resolution, "Video size WxH")->capture_default_str();
  run->add_option("--fps", video.fps, "Video frames per second")->capture_default_str();
  run->add_option("--speed", video.speed,
                  "Simulated seconds per video second (default: duration / 30)");
  run->add_option("--camera", video.camera, "View: top, chase or a camera of the scene")
      ->capture_default_str();
  run->add_option("--ghost", video.ghost,
                  "'kinematic': draw the kinematic plant's run as translucent ghosts");
  run->add_option("--encoder-nice", video.encoder_nice,
                  "How much nicer than formsim ffmpeg runs, 0..19 (lower it when other busy "
                  "processes share the machine)")
      ->capture_default_str();

  // validate
  std::optional<std::string> validate_path;
  CLI::App* validate = app.add_subcommand(
      "validate", "Check a scenario file (the report's when none is named) and print it resolved");
  validate->add_option("scenario", validate_path, "Scenario file (YAML)");
  validate->add_option("--set", overrides, "Override a scenario key")->take_all();

  // keys
  bool keys_markdown = false;
  CLI::App* keys = app.add_subcommand(
      "keys", "List every scenario key with its unit, range, default and doc");
  keys->add_flag("--markdown", keys_markdown, "Print the list as a Markdown page (docs/scenario-keys.md)");

  // export-model
  std::optional<std::string> export_scenario;
  std::string export_out;
  CLI::App* export_model =
      app.add_subcommand("export-model", "Write the MuJoCo scene (MJCF) of a scenario's team");
  export_model->add_option("scenario", export_scenario, "Scenario file (YAML)");
  export_model->add_option("--out", export_out, "Output MJCF file")->required();
  export_model->add_option("--set", overrides, "Override a scenario key")->take_all();

  // plot
  std::string plot_dir;
  CLI::App* plot = app.add_subcommand("plot", "Write the PNG figures of a run or study folder");
  plot->add_option("run_dir", plot_dir, "Run folder (formsim run) or study folder (formsim sweep)")->required();

  // sweep
  formsim::SweepRequest sweep_request;
  std::optional<std::string> sweep_shard;
  bool sweep_no_plots = false;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Fly every run of a study (grid x random samples x plants) and tabulate them");
  sweep->add_option("study", sweep_request.study_path, "Study file (YAML)")->required();
  sweep->add_option("--out", sweep_request.out_dir, "Study folder (shards may share it)")
      ->required();
  sweep->add_option("--jobs", sweep_request.jobs, "Runs flown at a time (default: the CPUs)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--shard", sweep_shard,
                    "I/N: fly runs k with k mod N == I (I from 0); default from "
                    "SLURM_ARRAY_TASK_ID/_MIN/_COUNT");
  sweep->add_flag("--resume", sweep_request.resume, "Skip runs that already have a result");
  sweep->add_flag("--collect", sweep_request.collect,
                  "Only build runs.csv and the figures from the results there are; exit 4 "
                  "naming the runs still missing");
  sweep->add_flag("--list", sweep_request.list,
                  "Print one shell command per run (for GNU parallel) and exit");
  sweep->add_option("--run-id", sweep_request.run_id, "Fly this one run of the study");
  sweep->add_flag("--no-plots", sweep_no_plots, "Do not draw the study figures");

  // compare
  std::optional<std::string> compare_scenario;
  formsim::CompareRequest compare_request;
  std::string compare_plants = "kinematic,dynamic";
  std::optional<std::string> compare_laws;
  bool compare_no_plots = false;
  CLI::App* compare = app.add_subcommand(
      "compare", "Run one scenario on several plants (and formation laws) and compare the runs");
  compare->add_option("scenario", compare_scenario, "Scenario file (YAML)");
  compare->add_option("--plants", compare_plants,
                      "Comma-separated plants; the first is the reference")
      ->capture_default_str();
  compare->add_option("--laws", compare_laws,
                      "Comma-separated formation laws (displacement, distance, bearing): fly each "
                      "on every plant, as --set controller.law=LAW would; runs labelled LAW-PLANT");
  compare->add_option("--out", compare_request.out_dir,
                      "Comparison folder (default: a new one under runs/)");
  compare->add_option("--set", overrides, "Override a scenario key (applies to every plant)")
      ->take_all();
  compare->add_flag("--force", compare_request.force, "Overwrite an existing comparison folder");
  compare->add_flag("--no-plots", compare_no_plots, "Do not write the PNG figures");
  compare->add_flag("--ablate", compare_request.ablate,
                    "Also fly the dynamic plant once per physical cause of its lag removed, "
                    "and once with the ground effect added (the inertia budget in "
                    "comparison.json and comparison.md)");
  formsim::VideoRequest& compare_video = compare_request.run_template.video;
  std::string compare_resolution = "1280x720";
  compare->add_option("--video", compare_video.video_path,
                      "MP4 of the dynamic run with the kinematic run as ghosts");
  compare->add_option("--still", compare_video.still_path, "The video's last frame as a PNG");
  compare->add_option("--resolution", compare_resolution, "Video size WxH")->capture_default_str();
  compare->add_option("--fps", compare_video.fps, "Video frames per second")->capture_default_str();
  compare->add_option("--speed", compare_video.speed, "Simulated seconds per video second");
  compare->add_option("--camera", compare_video.camera, "View: top, chase or a camera of the scene")
      ->capture_default_str();
  compare->add_option("--encoder-nice", compare_video.encoder_nice,
                      "How much nicer than formsim ffmpeg runs, 0..19")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "formsim: " << e.what() << " (see formsim --help)\n";
    return 2;
  }

  try {
    if (*run) {
      run_request.plots = !no_plots;
      run_request.progress = ::isatty(STDERR_FILENO) != 0;
      if (!ParseResolution(resolution, video.width, video.height)) {
        return Fail(2, "--resolution " + resolution + ": expected WIDTHxHEIGHT, e.g. 1280x720");
      }
      const formsim::Scenario scenario = LoadScenario(scenario_path, overrides, {run_request.plant});
      InstallSignalHandlers();
      const formsim::RunResult result = formsim::RunScenario(scenario, run_request, &g_stop);
      const formsim::RunOutcome& o = result.outcome;
      for (const std::string& r : result.airframe_rewrites) {
        std::cerr << "formsim: airframe " << scenario.dynamic.airframe << ": " << r << "\n";
      }
      if (result.warning) std::cerr << "formsim: warning: " << *result.warning << "\n";
      if (result.contact_warning) std::cerr << "formsim: warning: " << *result.contact_warning << "\n";
      std::cerr << "formsim: " << formsim::ToString(o.status) << ": " << o.sim_time_s
                << " s simulated on the " << run_request.plant << " plant in " << o.wall_time_s
                << " s";
      if (!o.message.empty()) std::cerr << " (" << o.message << ")";
      std::cerr << "\n";
      if (const auto& d = o.divergence) {
        std::cerr << "formsim: diverged at step " << d->step << ", t = " << d->t_s << " s";
        if (d->vehicle) std::cerr << ", vehicle " << *d->vehicle + 1;
        std::cerr << ": " << d->quantity << "; summary.json has \"divergence\"\n";
      }
      std::cout << result.out_dir << "\n";
      const int status = formsim::ExitStatus(o, g_signal);
      return status == 0 && result.warning ? 1 : status;
    }
    if (*validate) {
      const formsim::Scenario scenario = LoadScenario(validate_path, overrides, {});
      if (const auto note = formsim::DelayRoundingNote(scenario)) std::cerr << "formsim: note: " << *note << "\n";
      std::cout << formsim::ScenarioToYaml(scenario);
      return 0;
    }
    if (*keys) {
      std::cout << (keys_markdown ? formsim::ScenarioKeysMarkdown() : formsim::ScenarioKeysText());
      return 0;
    }
    if (*export_model) {
      const formsim::Scenario scenario = LoadScenario(export_scenario, overrides, {});
      formsim::ExportModel(scenario, export_out);
      std::cout << export_out << "\n";
      return 0;
    }
    if (*compare) {
      compare_request.plants.clear();
      std::stringstream list(compare_plants);
      for (std::string p; std::getline(list, p, ',');) compare_request.plants.push_back(p);
      if (compare_laws) {
        std::stringstream laws(*compare_laws);
        for (std::string l; std::getline(laws, l, ',');) compare_request.laws.push_back(l);
        if (compare_request.laws.empty()) return Fail(2, "--laws: name at least one law (displacement, distance, bearing)");
      }
      compare_request.plots = !compare_no_plots;
      if (!ParseResolution(compare_resolution, compare_video.width, compare_video.height)) {
        return Fail(2, "--resolution " + compare_resolution + ": expected WIDTHxHEIGHT, e.g. 1280x720");
      }
      compare_request.progress = ::isatty(STDERR_FILENO) != 0;
      const formsim::Scenario scenario =
          LoadScenario(compare_scenario, overrides, compare_request.plants);
      InstallSignalHandlers();
      const formsim::CompareResult result =
          formsim::CompareScenario(scenario, compare_request, &g_stop);
      if (result.warning) std::cerr << "formsim: warning: " << *result.warning << "\n";
      int status = 0;
      for (const formsim::RunResult& run : result.runs) {
        std::cerr << "formsim: " << run.out_dir << ": " << formsim::ToString(run.outcome.status)
                  << " in " << run.outcome.wall_time_s << " s\n";
        if (run.contact_warning) std::cerr << "formsim: warning: " << *run.contact_warning << "\n";
        status = std::max(status, formsim::ExitStatus(run.outcome, g_signal));
      }
      std::cout << result.out_dir << "\n";
      return status == 0 && result.warning ? 1 : status;
    }
    if (*plot) {
      const std::vector<std::string> figures = formsim::IsStudyFolder(plot_dir)
                                                   ? formsim::PlotStudy(plot_dir)
                                                   : formsim::PlotRun(plot_dir);
      for (const std::string& f : figures) std::cout << f << "\n";
      return 0;
    }
    if (*sweep) {
      if (sweep_shard) sweep_request.shard = formsim::ParseShard(*sweep_shard, "--shard");
      if (static_cast<int>(sweep_request.collect) + static_cast<int>(sweep_request.list) +
              static_cast<int>(sweep_request.run_id.has_value()) > 1) {
        return Fail(2, "sweep: --collect, --list and --run-id exclude each other");
      }
      sweep_request.plots = !sweep_no_plots;
      formsim::SweepProgressBar progress_bar(std::cerr);
      if (::isatty(STDERR_FILENO) != 0) sweep_request.progress = &progress_bar;
      // --list names this very program, so that its commands run the same build.
      char self[4096];
      const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
      sweep_request.program = n > 0 ? std::string(self, static_cast<size_t>(n)) : argv[0];
      InstallSignalHandlers();
      const int status = formsim::Sweep(sweep_request, &g_stop, std::cout, std::cerr);
      return status == 130 ? 128 + (g_signal > 0 ? g_signal : 2) : status;
    }
  } catch (const formsim::ScenarioLoadError& e) {
    return Fail(2, e.what());
  } catch (const formsim::UsageError& e) {
    return Fail(2, e.what());
  } catch (const std::exception& e) {
    return Fail(1, e.what());
  }
  return 0;
}
