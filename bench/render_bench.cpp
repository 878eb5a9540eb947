// Frames per second of the video pipeline against bare MuJoCo rendering of the same scene.
//
//   BM_BareRender      mjv_updateScene + mjr_render + mjr_readPixels of the team scene (top view,
//                      the renderer's settings), nothing else;
//   BM_RenderOverlays  TeamRenderer::Render without an encoder; third argument: 1 plots, 2 text
//                      (3 both, 0 only the 3-D overlays);
//   BM_Pipeline        TeamRenderer::Render (scene, trails, edges, formation ghost, text, plots,
//                      read-back, row flip) and the frame handed to ffmpeg (libx264) through the
//                      writer thread's queue, as `formsim run --video` does;
//   BM_PipelineSync    the same with the frame written to ffmpeg's pipe on the render thread;
//   BM_RgbToYuv420     the writer thread's colour conversion of one frame.
//
//   BM_PipelineShare   bare and pipeline frames alternating in blocks: the ratio of the two
//                      rates, which the machine's drift in speed does not move.
//
// Run on an idle machine:  build/bench/render_bench --benchmark_filter=Share   (about 4.5 min)
//                          build/bench/render_bench --benchmark_min_time=5
// llvmpipe starts one rasteriser thread per core (LP_NUM_THREADS overrides it).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <thread>

#include "formsim/core/formation.hpp"
#include "formsim/io/airframe_loader.hpp"
#include "formsim/io/palette_loader.hpp"
#include "formsim/render/frame_sinks.hpp"
#include "formsim/render/team_renderer.hpp"
#include "formsim/render/yuv.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {
namespace {

const std::string kModels = std::string(FORMSIM_SOURCE_DIR) + "/models";

TeamRendererConfig ReportConfig(int width, int height, int ghosts = 3) {
  const Scenario s = ReportScenario();
  TeamRendererConfig c;
  c.airframe = LoadAirframe(kModels, s.dynamic.airframe);
  c.palette = LoadPalette(kModels);
  c.initial_positions_ne_m = s.initial_positions_ne_m();
  const Graph g = s.MakeGraph();
  c.edges = g.edges();
  c.reference_positions_ne_m = Formation(g, s.displacements_ne_m).reference_positions_ne_m();
  c.framing = GroundBox::Around(c.initial_positions_ne_m, 6.0);
  c.width = width;
  c.height = height;
  c.ghost_count = ghosts;
  return c;
}

// Frame k of a made-up run: the team circles, so trails and plots fill as in a real video.
TeamFrame MovingFrame(const TeamRendererConfig& c, long k) {
  TeamFrame f;
  f.t_s = 0.45 * static_cast<double>(k);
  const double a = 0.01 * static_cast<double>(k);
  TeamMatrix p = c.initial_positions_ne_m;
  p.col(0).array() += 2.0 * std::sin(a);
  p.col(1).array() += 2.0 * (1.0 - std::cos(a));
  f.poses_W = LevelPoses(p, c.nominal_altitude_m);
  if (c.ghost_count > 0) f.ghost_poses_W = LevelPoses(p.array() + 0.5, c.nominal_altitude_m);
  f.bias_estimates_ne_mps = TeamMatrix::Constant(3, 2, 0.1 * (1.0 - std::exp(-a)));
  f.true_biases_ne_mps = TeamMatrix::Constant(3, 2, 0.1);
  f.edge_errors_ne_m = TeamMatrix::Constant(2, 2, std::exp(-a));
  f.phases.assign(3, VehiclePhase::kInFormation);
  return f;
}

// One bare frame: the team's scene drawn over the whole frame and read back, nothing of ours.
void BareFrame(TeamRenderer& team, mjvCamera& camera, std::vector<unsigned char>& rgb) {
  OffscreenRenderer& r = team.offscreen();
  const mjrRect viewport = r.full_viewport();
  r.BeginFrame(team.scene().data(), camera);
  r.DrawScene(viewport);
  mjr_readPixels(rgb.data(), nullptr, viewport, r.context());
  benchmark::DoNotOptimize(rgb.data());
}

// The video the pipeline benchmarks encode (FORMSIM_BENCH_X264_THREADS sets x264's threads).
VideoEncoderOptions BenchVideo(const TeamRendererConfig& c, const std::string& path) {
  VideoEncoderOptions video;
  video.output_path = path;
  video.width = c.width;
  video.height = c.height;
  if (const char* t = std::getenv("FORMSIM_BENCH_X264_THREADS")) video.threads = std::atoi(t);
  return video;
}

// Frame k rendered into a buffer of the pipeline and handed to it, as VideoRecorder does.
void PushFrame(TeamRenderer& team, const TeamRendererConfig& c, long k, FramePipeline& pipeline) {
  RgbImage frame = pipeline.TakeBuffer();
  team.Render(MovingFrame(c, k), frame);
  pipeline.Push(std::move(frame));
}

void BM_BareRender(benchmark::State& state) {
  const TeamRendererConfig c = ReportConfig(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  // The same scene, options and camera as the pipeline's, drawn without anything of ours.
  TeamRenderer team(c);
  mjvCamera camera = team.top_camera();
  std::vector<unsigned char> rgb(static_cast<size_t>(c.width) * c.height * 3);
  team.scene().SetPoses(MovingFrame(c, 0).poses_W, {});
  for (auto _ : state) BareFrame(team, camera, rgb);
  state.SetItemsProcessed(state.iterations());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void Pipeline(benchmark::State& state, int queue) {
  const TeamRendererConfig c = ReportConfig(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  TeamRenderer team(c);
  const VideoEncoderOptions video = BenchVideo(c, "/tmp/formsim_render_bench.mp4");
  std::vector<std::unique_ptr<FrameSink>> sinks;
  sinks.push_back(std::make_unique<VideoSink>(video));
  FramePipeline pipeline(std::move(sinks), queue);
  // Warm-up through the whole pipeline: the trails fill, ffmpeg starts (loads its libraries and
  // opens x264, some 0.2 s) and x264's lookahead fills. A run pays that once per video.
  long k = 0;
  for (; k < 200; ++k) PushFrame(team, c, k, pipeline);
  const double warm_up_blocked_s = pipeline.blocked_s();
  for (auto _ : state) PushFrame(team, c, k++, pipeline);
  pipeline.Finish();  // after the timed loop: the encoder's tail is not a frame's cost
  for (const std::string& e : pipeline.errors()) state.SkipWithError(e.c_str());
  std::remove(video.output_path.c_str());
  state.SetItemsProcessed(state.iterations());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["blocked_ms_per_frame"] =
      1000.0 * (pipeline.blocked_s() - warm_up_blocked_s) / static_cast<double>(state.iterations());
}

// TeamRenderer::Render alone: the overlays' and the read-back's share, without the encoder.
void BM_RenderOverlays(benchmark::State& state) {
  TeamRendererConfig c = ReportConfig(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  c.plots = (state.range(2) & 1) != 0;
  c.text = (state.range(2) & 2) != 0;
  TeamRenderer team(c);
  long k = 0;
  RgbImage image;
  for (; k < 200; ++k) team.Render(MovingFrame(c, k), image);
  for (auto _ : state) team.Render(MovingFrame(c, k++), image);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Bare and pipeline frames in alternating blocks within one process: this machine's speed drifts
// by a third within minutes, so rates measured minutes apart do not compare; blocks a few
// seconds apart do. One iteration is a block of bare frames, then a block of pipeline frames,
// then a pause in which ffmpeg finishes what it was given (at most the queue and the pipe, a
// few frames, so a bare block never runs beside the encoder). Arguments: width, height, ghost
// airframes (0: `formsim run --video`; 3: `formsim compare --video`), encode (0: frames are
// rendered and dropped, which shows the overlays' share alone). share_pct is the pipeline's
// rate as a percentage of the bare rate.
void BM_PipelineShare(benchmark::State& state) {
  const TeamRendererConfig c = ReportConfig(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                                            static_cast<int>(state.range(2)));
  constexpr int kBlock = 150;
  TeamRenderer team(c);
  std::vector<unsigned char> rgb(static_cast<size_t>(c.width) * c.height * 3);
  const VideoEncoderOptions video = BenchVideo(c, "/tmp/formsim_render_bench_share.mp4");
  std::vector<std::unique_ptr<FrameSink>> sinks;
  if (state.range(3) != 0) sinks.push_back(std::make_unique<VideoSink>(video));
  FramePipeline pipeline(std::move(sinks), 3);
  long k = 0;
  for (; k < 200; ++k) PushFrame(team, c, k, pipeline);  // trails fill, ffmpeg starts
  using Clock = std::chrono::steady_clock;
  mjvCamera camera = team.top_camera();
  double bare_s = 0.0, pipeline_s = 0.0;
  long frames = 0;
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    team.scene().SetPoses(MovingFrame(c, k).poses_W, {});
    const Clock::time_point t0 = Clock::now();
    for (int i = 0; i < kBlock; ++i) BareFrame(team, camera, rgb);
    const Clock::time_point t1 = Clock::now();
    for (int i = 0; i < kBlock; ++i) PushFrame(team, c, k++, pipeline);
    const Clock::time_point t2 = Clock::now();
    bare_s += std::chrono::duration<double>(t1 - t0).count();
    pipeline_s += std::chrono::duration<double>(t2 - t1).count();
    frames += kBlock;
  }
  pipeline.Finish();
  for (const std::string& e : pipeline.errors()) state.SkipWithError(e.c_str());
  std::remove(video.output_path.c_str());
  const double bare_fps = static_cast<double>(frames) / bare_s;
  const double pipeline_fps = static_cast<double>(frames) / pipeline_s;
  state.counters["bare_fps"] = bare_fps;
  state.counters["pipeline_fps"] = pipeline_fps;
  state.counters["share_pct"] = 100.0 * pipeline_fps / bare_fps;
}

// The writer thread's colour conversion of one frame (yuv.hpp), which ffmpeg's swscale did before.
void BM_RgbToYuv420(benchmark::State& state) {
  RgbImage frame;
  frame.Resize(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (size_t k = 0; k < frame.rgb.size(); ++k) frame.rgb[k] = static_cast<std::uint8_t>((k * 7919) >> 5);
  std::vector<std::uint8_t> i420;
  for (auto _ : state) {
    RgbToYuv420(frame, i420);
    benchmark::DoNotOptimize(i420.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Pipeline(benchmark::State& state) { Pipeline(state, 3); }
void BM_PipelineSync(benchmark::State& state) { Pipeline(state, 0); }

BENCHMARK(BM_BareRender)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderOverlays)->Args({640, 480, 3})->Args({640, 480, 2})->Args({640, 480, 1})->Args({640, 480, 0})->Args({1280, 720, 3})->Args({1280, 720, 2})->Args({1280, 720, 1})->Args({1280, 720, 0})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Pipeline)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PipelineShare)
    ->ArgsProduct({{640}, {480}, {0, 3}, {1, 0}})
    ->ArgsProduct({{1280}, {720}, {0, 3}, {1, 0}})
    ->Iterations(8)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RgbToYuv420)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PipelineSync)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
