#include "formsim/app/data_dir.hpp"

#include <dlfcn.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace formsim {
namespace {

namespace fs = std::filesystem;

// The absolute path of the file this code was loaded from: the formsim program, or the Python
// extension (which links this library too). For the program, dladdr() names it as it was
// started (argv[0], perhaps relative or found on PATH), so /proc/self/exe says where it is.
fs::path CodeFile() {
  Dl_info info{};
  std::error_code ec;
  if (dladdr(reinterpret_cast<void*>(&DataDir), &info) == 0 || info.dli_fname == nullptr ||
      *info.dli_fname == '\0' || std::strcmp(info.dli_fname, program_invocation_name) == 0) {
    return fs::read_symlink("/proc/self/exe", ec);
  }
  const fs::path p = fs::weakly_canonical(info.dli_fname, ec);
  return ec ? fs::path() : p;
}

// Whether @p file lies in the build tree @p build_dir (both absolute).
bool InBuildTree(const fs::path& file, const fs::path& build_dir) {
  const fs::path rel = file.lexically_relative(build_dir);
  return !rel.empty() && *rel.begin() != "..";
}

std::string FindDataDir() {
  const fs::path code = CodeFile();
  std::error_code ec;
  if (!code.empty() && !InBuildTree(code, fs::weakly_canonical(FORMSIM_BUILD_DIR, ec))) {
    // An installed copy: the data installed with it, found from where the code is, so that a
    // prefix moved after installing (or cmake --install --prefix DIR) still finds its own.
    for (const char* rel : {FORMSIM_DATA_FROM_BINDIR, FORMSIM_DATA_FROM_PYTHONDIR}) {
      const fs::path dir = (code.parent_path() / rel).lexically_normal();
      if (fs::is_directory(dir / "models", ec)) return dir.string();
    }
  }
  return FORMSIM_SOURCE_DATA_DIR;
}

}  // namespace

std::string DataDir() {
  if (const char* env = std::getenv("FORMSIM_DATA_DIR"); env != nullptr && *env != '\0') return env;
  static const std::string dir = FindDataDir();
  return dir;
}

}  // namespace formsim
