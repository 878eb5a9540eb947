#pragma once
/// @file
/// `formsim sweep`'s progress bar on a terminal: runs done, failed, and the ETA.

#include <chrono>
#include <ostream>

#include "formsim/app/sweep.hpp"

namespace formsim {

/// Draws "formsim sweep: [###...] D/T done, F failed, ETA S s" on one line of @p err, redrawn
/// at most 5 times a second (and always for the last run), and clears the line at the end. The
/// ETA is the mean time per finished run, since OnStart, times the runs left.
class SweepProgressBar final : public SweepObserver {
 public:
  explicit SweepProgressBar(std::ostream& err) : err_(err) {}
  void OnStart(long total) override;
  void OnRunDone(long done, long failed, long total) override;
  void OnFinish() override;

 private:
  std::ostream& err_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace formsim
