#include "formsim/render/offscreen.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace formsim {
namespace {

[[noreturn]] void ThrowMujocoError(const char* message) {
  throw RenderError(std::string("MuJoCo renderer: ") + message);
}

// Mesa's llvmpipe limit on renderbuffer sides (GL_MAX_RENDERBUFFER_SIZE).
constexpr int kMaxSide = 16384;

// The OSMesa entry points formsim uses, from a libOSMesa loaded at run time with RTLD_GLOBAL, so
// that MuJoCo's loader finds OSMesaGetProcAddress in the global scope, and so that a machine
// without OSMesa gets a message instead of a program that cannot start.
struct OsMesaApi {
  void* library = nullptr;
  decltype(&OSMesaCreateContextExt) create = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;
  std::string load_error;
};

const OsMesaApi& LoadOsMesa() {
  static const OsMesaApi api = [] {
    OsMesaApi a;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
      if ((a.library = dlopen(name, RTLD_NOW | RTLD_GLOBAL)) != nullptr) break;
    }
    if (a.library == nullptr) {
      const char* e = dlerror();
      a.load_error = e != nullptr ? e : "not found";
      return a;
    }
    a.create = reinterpret_cast<decltype(a.create)>(dlsym(a.library, "OSMesaCreateContextExt"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(dlsym(a.library, "OSMesaMakeCurrent"));
    a.destroy = reinterpret_cast<decltype(a.destroy)>(dlsym(a.library, "OSMesaDestroyContext"));
    a.get_proc = reinterpret_cast<decltype(a.get_proc)>(dlsym(a.library, "OSMesaGetProcAddress"));
    return a;
  }();
  return api;
}

// What MuJoCo's GL loader will pick (see the header): the first of these found globally.
std::string LoaderChoice() {
  void* self = dlopen(nullptr, RTLD_NOW | RTLD_GLOBAL);
  const char* choice = "none";
  for (const char* name : {"eglGetProcAddress", "OSMesaGetProcAddress", "glXGetProcAddressARB"}) {
    if (dlsym(self, name) != nullptr) {
      choice = name;
      break;
    }
  }
  dlclose(self);
  return choice;
}

}  // namespace

ScopedMujocoErrorsThrow::ScopedMujocoErrorsThrow() : previous_(mju_user_error) {
  mju_user_error = &ThrowMujocoError;
}
ScopedMujocoErrorsThrow::~ScopedMujocoErrorsThrow() { mju_user_error = previous_; }

struct OsMesaContext::Impl {
  const OsMesaApi* api = nullptr;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(16 * 16 * 4);
};

OsMesaContext::OsMesaContext() : impl_(std::make_unique<Impl>()) {
  const OsMesaApi& api = LoadOsMesa();
  if (api.library == nullptr) {
    throw RenderError("off-screen rendering needs OSMesa (Debian package libosmesa6): " +
                      api.load_error);
  }
  if (!api.create || !api.make_current || !api.destroy || !api.get_proc) {
    throw RenderError("libOSMesa lacks the OSMesa 11 entry points formsim needs");
  }
  const std::string choice = LoaderChoice();
  if (choice != "OSMesaGetProcAddress") {
    throw RenderError("MuJoCo's GL loader would use " + choice +
                      " instead of OSMesaGetProcAddress (is libEGL loaded into this process?)");
  }
  impl_->api = &api;
  // RGBA, 24-bit depth, 8-bit stencil, no accumulation buffer (as record.cc).
  impl_->context = api.create(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->context == nullptr) throw RenderError("OSMesa could not create an OpenGL context");
  if (!api.make_current(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 16, 16)) {
    api.destroy(impl_->context);
    throw RenderError("OSMesa could not make its OpenGL context current");
  }
}

OsMesaContext::~OsMesaContext() {
  if (impl_ && impl_->context != nullptr) impl_->api->destroy(impl_->context);
}

std::string OsMesaContext::renderer() const {
  using GetString = const GLubyte* (*)(GLenum);
  const auto get_string = reinterpret_cast<GetString>(impl_->api->get_proc("glGetString"));
  const GLubyte* s = get_string != nullptr ? get_string(GL_RENDERER) : nullptr;
  return s != nullptr ? reinterpret_cast<const char*>(s) : "unknown";
}

MjvSceneHandle::MjvSceneHandle(const mjModel& model, int max_geoms) {
  mjv_defaultScene(&scene_);
  mjv_makeScene(&model, &scene_, max_geoms);
}

MjrContextHandle::MjrContextHandle(const mjModel& model, int font_scale) {
  mjr_defaultContext(&context_);
  try {
    mjr_makeContext(&model, &context_, font_scale);
  } catch (...) {
    mjr_freeContext(&context_);
    throw;
  }
}

int FontScaleFor(int height_px) {
  if (height_px >= 1400) return mjFONTSCALE_250;
  if (height_px >= 1000) return mjFONTSCALE_200;
  if (height_px >= 700) return mjFONTSCALE_150;
  return mjFONTSCALE_100;
}

void KeepFreedMemoryForRendering() {
  // llvmpipe allocates and frees buffers of a megabyte or more in every frame. With glibc's
  // default trim threshold the freed top of each heap goes back to the kernel and the next frame
  // takes it again as fresh pages: 450 page faults a frame at 640x480, measured with `perf stat
  // -e page-faults` on render_bench, and a quarter of the process's CPU time. Keeping up to
  // 1 GiB of freed memory in the process removes most of them. Process-wide and idempotent.
  static std::once_flag once;
  std::call_once(once, [] { mallopt(M_TRIM_THRESHOLD, 1 << 30); });
}

OffscreenRenderer::OffscreenRenderer(mjModel& model, int width, int height, int max_geoms)
    : model_(model), width_(width), height_(height) {
  KeepFreedMemoryForRendering();
  const int max_w = std::min(model.vis.global.offwidth, kMaxSide);
  const int max_h = std::min(model.vis.global.offheight, kMaxSide);
  if (width < 16 || height < 16 || width > max_w || height > max_h) {
    throw RenderError("resolution " + std::to_string(width) + "x" + std::to_string(height) +
                      " is outside 16x16 .. " + std::to_string(max_w) + "x" +
                      std::to_string(max_h) + " (the scene's off-screen buffer)");
  }
  model.vis.global.offwidth = width;
  model.vis.global.offheight = height;
  gl_ = std::make_unique<OsMesaContext>();
  scene_ = std::make_unique<MjvSceneHandle>(model, max_geoms);
  context_ = std::make_unique<MjrContextHandle>(model, FontScaleFor(height));
  mjr_setBuffer(mjFB_OFFSCREEN, context_->get());
  if (context_->get()->currentBuffer != mjFB_OFFSCREEN) {
    throw RenderError("MuJoCo could not select its off-screen framebuffer");
  }
  mjv_defaultOption(&options_);
}

void OffscreenRenderer::BeginFrame(mjData& data, mjvCamera& camera) {
  mjv_updateScene(&model_, &data, &options_, nullptr, &camera, mjCAT_ALL,
                  scene());
}

void OffscreenRenderer::DrawScene(const mjrRect& viewport) { mjr_render(viewport, scene(), context()); }

void OffscreenRenderer::ReadPixels(RgbImage& out) {
  const size_t row = static_cast<size_t>(width_) * 3;
  bottom_up_.resize(row * static_cast<size_t>(height_));
  mjr_readPixels(bottom_up_.data(), nullptr, full_viewport(), context());
  if (const int error = mjr_getError(); error != 0) {
    throw RenderError("OpenGL error " + std::to_string(error) + " while reading the frame");
  }
  out.Resize(width_, height_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(out.rgb.data() + static_cast<size_t>(y) * row,
                bottom_up_.data() + static_cast<size_t>(height_ - 1 - y) * row, row);
  }
}

}  // namespace formsim
