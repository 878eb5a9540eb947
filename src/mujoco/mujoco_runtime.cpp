// MuJoCo, loaded when it is first called.
//
// A program that links libmujoco pays for it at every start: the library and the six it brings
// are mapped and relocated before main(). A C program linked with it started in 4.0 ms, against
// 2.7 ms for a C++ program with libstdc++ alone (docs/performance.md), and most formsim
// processes never call it: the kinematic and lagged plants, studies of them, --help, plotting.
// So formsim_mujoco does not link libmujoco. It defines the MuJoCo functions formsim calls (the
// header's declarations, so the compiler checks every signature) and each forwards to the real
// one, looked up in the library that the first call opens with dlopen. It is the real MuJoCo all
// the same, the one CMake found (FORMSIM_MUJOCO_LIBRARY), only opened later.
//
// MuJoCo's two handler variables are the exception: formsim sets and reads them (mj_model.cpp,
// offscreen.cpp, tests), so they are defined here as formsim's own, and every call copies them
// into the library's before it goes in (only when they changed, so that calls on several
// threads only read them).
//
// A function formsim starts to call must be added below; the link fails until it is.

#include <dlfcn.h>

#include <mujoco/mujoco.h>

#include <stdexcept>
#include <string>

extern "C" {
void (*mju_user_error)(const char*) = nullptr;
void (*mju_user_warning)(const char*) = nullptr;
}

namespace formsim {
namespace {

struct Library {
  void* handle = nullptr;
  void (**error)(const char*) = nullptr;    // the library's mju_user_error
  void (**warning)(const char*) = nullptr;  // and mju_user_warning
};

void* Lookup(void* handle, const char* name) {
  void* symbol = dlsym(handle, name);
  if (symbol == nullptr) {
    throw std::runtime_error(std::string("MuJoCo: ") + FORMSIM_MUJOCO_LIBRARY + " has no " + name);
  }
  return symbol;
}

const Library& Mujoco() {
  static const Library library = [] {
    Library l;
    // Global, as if linked: MuJoCo's renderer finds OpenGL's entry points in the global scope.
    l.handle = dlopen(FORMSIM_MUJOCO_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
    if (l.handle == nullptr) {
      const char* why = dlerror();
      throw std::runtime_error(std::string("MuJoCo: cannot load ") + FORMSIM_MUJOCO_LIBRARY +
                               " (" + (why != nullptr ? why : "unknown error") + ")");
    }
    l.error = reinterpret_cast<void (**)(const char*)>(Lookup(l.handle, "mju_user_error"));
    l.warning = reinterpret_cast<void (**)(const char*)>(Lookup(l.handle, "mju_user_warning"));
    return l;
  }();
  return library;
}

// The library's function @p name, as the type of its declaration.
template <class Function>
Function Resolve(const char* name) {
  return reinterpret_cast<Function>(Lookup(Mujoco().handle, name));
}

// Before each call: formsim's handlers into the library's variables.
void SyncHandlers() {
  const Library& l = Mujoco();
  if (*l.error != mju_user_error) *l.error = mju_user_error;
  if (*l.warning != mju_user_warning) *l.warning = mju_user_warning;
}

}  // namespace
}  // namespace formsim

// The function's pointer is looked up at its first call (a function-local static, initialised
// once even when threads race to it); the handlers are copied in at every call.
#define FORMSIM_MJ(name)                                                      \
  static const auto fn = formsim::Resolve<decltype(&::name)>(#name);          \
  formsim::SyncHandlers()

extern "C" {

// Models, data and the virtual file system.
mjModel* mj_loadXML(const char* filename, const mjVFS* vfs, char* error, int error_sz) {
  FORMSIM_MJ(mj_loadXML);
  return fn(filename, vfs, error, error_sz);
}
void mj_deleteModel(mjModel* m) {
  FORMSIM_MJ(mj_deleteModel);
  fn(m);
}
mjData* mj_makeData(const mjModel* m) {
  FORMSIM_MJ(mj_makeData);
  return fn(m);
}
mjData* mj_copyData(mjData* dest, const mjModel* m, const mjData* src) {
  FORMSIM_MJ(mj_copyData);
  return fn(dest, m, src);
}
void mj_resetData(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_resetData);
  fn(m, d);
}
void mj_deleteData(mjData* d) {
  FORMSIM_MJ(mj_deleteData);
  fn(d);
}
void mj_defaultVFS(mjVFS* vfs) {
  FORMSIM_MJ(mj_defaultVFS);
  fn(vfs);
}
int mj_makeEmptyFileVFS(mjVFS* vfs, const char* filename, int filesize) {
  FORMSIM_MJ(mj_makeEmptyFileVFS);
  return fn(vfs, filename, filesize);
}
int mj_findFileVFS(const mjVFS* vfs, const char* filename) {
  FORMSIM_MJ(mj_findFileVFS);
  return fn(vfs, filename);
}
void mj_deleteVFS(mjVFS* vfs) {
  FORMSIM_MJ(mj_deleteVFS);
  fn(vfs);
}
int mj_name2id(const mjModel* m, int type, const char* name) {
  FORMSIM_MJ(mj_name2id);
  return fn(m, type, name);
}
const char* mj_id2name(const mjModel* m, int type, int id) {
  FORMSIM_MJ(mj_id2name);
  return fn(m, type, id);
}

// Simulation.
void mj_step(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_step);
  fn(m, d);
}
void mj_forward(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_forward);
  fn(m, d);
}
void mj_fwdActuation(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_fwdActuation);
  fn(m, d);
}
void mj_kinematics(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_kinematics);
  fn(m, d);
}
void mj_camlight(const mjModel* m, mjData* d) {
  FORMSIM_MJ(mj_camlight);
  fn(m, d);
}

// Abstract visualisation.
void mjv_defaultCamera(mjvCamera* cam) {
  FORMSIM_MJ(mjv_defaultCamera);
  fn(cam);
}
void mjv_defaultOption(mjvOption* opt) {
  FORMSIM_MJ(mjv_defaultOption);
  fn(opt);
}
void mjv_defaultFigure(mjvFigure* fig) {
  FORMSIM_MJ(mjv_defaultFigure);
  fn(fig);
}
void mjv_defaultScene(mjvScene* scn) {
  FORMSIM_MJ(mjv_defaultScene);
  fn(scn);
}
void mjv_makeScene(const mjModel* m, mjvScene* scn, int maxgeom) {
  FORMSIM_MJ(mjv_makeScene);
  fn(m, scn, maxgeom);
}
void mjv_freeScene(mjvScene* scn) {
  FORMSIM_MJ(mjv_freeScene);
  fn(scn);
}
void mjv_updateScene(const mjModel* m, mjData* d, const mjvOption* opt, const mjvPerturb* pert,
                     mjvCamera* cam, int catmask, mjvScene* scn) {
  FORMSIM_MJ(mjv_updateScene);
  fn(m, d, opt, pert, cam, catmask, scn);
}
void mjv_initGeom(mjvGeom* geom, int type, const mjtNum size[3], const mjtNum pos[3],
                  const mjtNum mat[9], const float rgba[4]) {
  FORMSIM_MJ(mjv_initGeom);
  fn(geom, type, size, pos, mat, rgba);
}
void mjv_makeConnector(mjvGeom* geom, int type, mjtNum width, mjtNum a0, mjtNum a1, mjtNum a2,
                       mjtNum b0, mjtNum b1, mjtNum b2) {
  FORMSIM_MJ(mjv_makeConnector);
  fn(geom, type, width, a0, a1, a2, b0, b1, b2);
}
mjvGLCamera mjv_averageCamera(const mjvGLCamera* cam1, const mjvGLCamera* cam2) {
  FORMSIM_MJ(mjv_averageCamera);
  return fn(cam1, cam2);
}

// OpenGL rendering.
void mjr_defaultContext(mjrContext* con) {
  FORMSIM_MJ(mjr_defaultContext);
  fn(con);
}
void mjr_makeContext(const mjModel* m, mjrContext* con, int fontscale) {
  FORMSIM_MJ(mjr_makeContext);
  fn(m, con, fontscale);
}
void mjr_freeContext(mjrContext* con) {
  FORMSIM_MJ(mjr_freeContext);
  fn(con);
}
void mjr_setBuffer(int framebuffer, mjrContext* con) {
  FORMSIM_MJ(mjr_setBuffer);
  fn(framebuffer, con);
}
void mjr_render(mjrRect viewport, mjvScene* scn, const mjrContext* con) {
  FORMSIM_MJ(mjr_render);
  fn(viewport, scn, con);
}
void mjr_readPixels(unsigned char* rgb, float* depth, mjrRect viewport, const mjrContext* con) {
  FORMSIM_MJ(mjr_readPixels);
  fn(rgb, depth, viewport, con);
}
void mjr_rectangle(mjrRect viewport, float r, float g, float b, float a) {
  FORMSIM_MJ(mjr_rectangle);
  fn(viewport, r, g, b, a);
}
void mjr_text(int font, const char* txt, const mjrContext* con, float x, float y, float r, float g,
              float b) {
  FORMSIM_MJ(mjr_text);
  fn(font, txt, con, x, y, r, g, b);
}
void mjr_figure(mjrRect viewport, mjvFigure* fig, const mjrContext* con) {
  FORMSIM_MJ(mjr_figure);
  fn(viewport, fig, con);
}
int mjr_getError(void) {
  FORMSIM_MJ(mjr_getError);
  return fn();
}

}  // extern "C"
