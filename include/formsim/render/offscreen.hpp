#pragma once
/// @file
/// Off-screen OpenGL through OSMesa (Mesa's software rasteriser, llvmpipe) and MuJoCo's renderer
/// (mjv_* abstract scene, mjr_* OpenGL context) drawing into its off-screen framebuffer, as
/// MuJoCo's sample/record.cc does.
///
/// How MuJoCo finds OpenGL. MuJoCo 2.2.2 as Debian builds it does not link any GL library: its GL
/// loader looks up, in the process' global scope, eglGetProcAddress, then OSMesaGetProcAddress,
/// then glXGetProcAddressARB, and uses the first one found for every GL function. formsim links
/// libOSMesa directly, so OSMesaGetProcAddress is found (libGL, if something loads it, does not
/// export the first two). If libEGL is in the process MuJoCo would take EGL's functions, which
/// cannot drive an OSMesa context: OffscreenContext refuses to start then, with a clear error.
/// No formsim code calls gl* directly (those symbols could resolve to libGL's dispatch); what it
/// needs goes through OSMesaGetProcAddress.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "formsim/render/image.hpp"

namespace formsim {

/// Rendering cannot start or failed (no OSMesa, no context, framebuffer incomplete, too large).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// While alive, MuJoCo errors (mju_error, which by default prints, waits for Enter and exits)
/// throw RenderError instead. MuJoCo's rendering code is C compiled with unwind tables, so the
/// exception passes through it; whatever MuJoCo was building is then abandoned and released by
/// the owners below. Not thread-safe (mju_user_error is global): render from one thread.
class ScopedMujocoErrorsThrow {
 public:
  ScopedMujocoErrorsThrow();
  ~ScopedMujocoErrorsThrow();
  ScopedMujocoErrorsThrow(const ScopedMujocoErrorsThrow&) = delete;
  ScopedMujocoErrorsThrow& operator=(const ScopedMujocoErrorsThrow&) = delete;

 private:
  void (*previous_)(const char*);
};

/// An OSMesa context, current on the calling thread while alive. MuJoCo draws into its own
/// framebuffer object, so OSMesa's window-system buffer is a token 16 x 16 pixels.
class OsMesaContext {
 public:
  /// @throws RenderError if OSMesa cannot create the context or make it current, or if libEGL is
  ///         loaded (see the file comment).
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// mjvScene, owned (mjv_makeScene / mjv_freeScene).
class MjvSceneHandle {
 public:
  MjvSceneHandle(const mjModel& model, int max_geoms);
  ~MjvSceneHandle() { mjv_freeScene(&scene_); }
  MjvSceneHandle(const MjvSceneHandle&) = delete;
  MjvSceneHandle& operator=(const MjvSceneHandle&) = delete;
  mjvScene* get() { return &scene_; }

 private:
  mjvScene scene_;
};

/// mjrContext, owned (mjr_makeContext / mjr_freeContext); needs a current GL context.
class MjrContextHandle {
 public:
  /// @throws RenderError (through ScopedMujocoErrorsThrow) if MuJoCo cannot build it.
  MjrContextHandle(const mjModel& model, int font_scale);
  ~MjrContextHandle() { mjr_freeContext(&context_); }
  MjrContextHandle(const MjrContextHandle&) = delete;
  MjrContextHandle& operator=(const MjrContextHandle&) = delete;
  mjrContext* get() { return &context_; }

 private:
  mjrContext context_;
};

/// Everything needed to draw one model off screen at a fixed resolution: the GL context, the
/// MuJoCo context with its framebuffer sized to the resolution, an abstract scene, options.
///
/// Use: BeginFrame(data, camera) (mjv_updateScene), add geoms to scene(), DrawScene(viewport)
/// (mjr_render), 2-D overlays with context(), then ReadPixels(). The model must outlive this.
class OffscreenRenderer {
 public:
  /// @param model its vis.global.offwidth/offheight are the largest frame it may render; they
  ///        are lowered to width x height (the framebuffer is that size).
  /// @param max_geoms room in the abstract scene for the model's geoms plus the caller's.
  /// @throws RenderError if width x height exceeds the model's off-screen size or 16384, or the
  ///         GL context or framebuffer cannot be made.
  OffscreenRenderer(mjModel& model, int width, int height, int max_geoms);

  int width() const { return width_; }
  int height() const { return height_; }
  mjrRect full_viewport() const { return mjrRect{0, 0, width_, height_}; }
  mjvScene* scene() { return scene_->get(); }
  mjrContext* context() { return context_->get(); }
  mjvOption& options() { return options_; }
  const OsMesaContext& gl() const { return *gl_; }

  /// mjv_updateScene for @p data seen through @p camera: the model's geoms only.
  void BeginFrame(mjData& data, mjvCamera& camera);
  /// mjr_render of scene() into @p viewport (pixels from the bottom left, as MuJoCo counts).
  void DrawScene(const mjrRect& viewport);
  /// mjr_readPixels of the whole frame, rows reordered top-down. @throws RenderError on a GL error.
  void ReadPixels(RgbImage& out);

 private:
  ScopedMujocoErrorsThrow errors_;
  const mjModel& model_;
  int width_;
  int height_;
  std::unique_ptr<OsMesaContext> gl_;
  std::unique_ptr<MjvSceneHandle> scene_;
  std::unique_ptr<MjrContextHandle> context_;
  mjvOption options_;
  std::vector<unsigned char> bottom_up_;
};

/// Sets glibc's trim threshold so that memory llvmpipe frees stays in the process (offscreen.cpp
/// explains the measurement). Called by every OffscreenRenderer.
void KeepFreedMemoryForRendering();

/// Font scale for mjr_makeContext that keeps text readable at a frame height (mjFONTSCALE_*).
int FontScaleFor(int height_px);

}  // namespace formsim
