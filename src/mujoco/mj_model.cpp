#include "formsim/mujoco/mj_model.hpp"

#include <array>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace formsim {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

constexpr std::array<const char*, mjNWARNING> kWarningNames = {
    "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
    "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};

// MuJoCo's default handlers print, append to MUJOCO_LOG.TXT in the working directory, and (for
// errors) exit the process. formsim reads warnings from mjData's counters (NewMujocoWarnings),
// so warnings stay quiet here; an error becomes an exception, so that the run can still write
// what it has (x86-64 Linux builds carry unwind tables through MuJoCo's C frames).
void QuietWarning(const char* /*message*/) {}
[[noreturn]] void ThrowError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}

void InstallHandlers() {
  static const bool installed = [] {
    mju_user_warning = QuietWarning;
    mju_user_error = ThrowError;
    return true;
  }();
  (void)installed;
}

}  // namespace

MjModelPtr CompileMjcf(const std::string& xml) {
  InstallHandlers();
  // mjVFS holds 2000 file names of 1000 bytes: far too large for the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "formsim_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  std::array<char, 1024> error{};
  // A study flies runs on worker threads, each with its own models; compiling is the one step
  // that goes through MuJoCo's parser and compiler state, so it is done one model at a time.
  static std::mutex compile_mutex;
  MjModelPtr model;
  {
    const std::lock_guard<std::mutex> lock(compile_mutex);
    model.reset(mj_loadXML(name, vfs.get(), error.data(), static_cast<int>(error.size())));
  }
  if (!model)
    throw std::runtime_error(std::string("MuJoCo cannot compile the model: ") + error.data());
  // A compiled model with text in the error buffer compiled with a warning: ours must be clean.
  if (error[0] != '\0')
    throw std::runtime_error(std::string("MuJoCo model warning: ") + error.data());
  return model;
}

MjDataPtr MakeMjData(const mjModel& model) {
  MjDataPtr data(mj_makeData(&model));
  if (!data) throw std::runtime_error("MuJoCo cannot allocate mjData");
  return data;
}

std::string NewMujocoWarnings(const mjData& data, const int* baseline_counts) {
  std::string out;
  for (int w = 0; w < mjNWARNING; ++w) {
    const int before = baseline_counts != nullptr ? baseline_counts[w] : 0;
    const int now = data.warning[w].number;
    if (now > before) {
      if (!out.empty()) out += ", ";
      out += std::string(kWarningNames[static_cast<size_t>(w)]) + " (x" +
             std::to_string(now - before) + ", info " + std::to_string(data.warning[w].lastinfo) +
             ")";
    }
  }
  return out;
}

}  // namespace formsim
