#include "formsim/cli/sweep_progress.hpp"

#include <cstdio>
#include <string>

namespace formsim {

void SweepProgressBar::OnStart(long) { start_ = std::chrono::steady_clock::now(); }

void SweepProgressBar::OnRunDone(long done, long failed, long total) {
  const auto now = std::chrono::steady_clock::now();
  if (done != total && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done)
                              : 0.0;
  const int width = 30;
  const int filled = total > 0 ? static_cast<int>(width * done / total) : width;
  char line[200];
  std::snprintf(line, sizeof(line), "\rformsim sweep: [%s%s] %ld/%ld done, %ld failed, ETA %.0f s",
                std::string(static_cast<size_t>(filled), '#').c_str(),
                std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total, failed,
                eta);
  err_ << line << std::flush;
}

void SweepProgressBar::OnFinish() { err_ << "\r\033[K" << std::flush; }

}  // namespace formsim
