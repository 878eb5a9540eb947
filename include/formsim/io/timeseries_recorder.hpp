#pragma once
/// @file
/// timeseries.csv: one row every `output.log_every` steps, and always the last instant.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "formsim/core/format.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// Pairs whose distance is logged: every pair i < j for teams of up to 10 vehicles, else every
/// edge (smaller id first). 0-based.
std::vector<std::pair<int, int>> LoggedPairs(const Scenario& scenario);

/// Writes timeseries.csv. Columns (a contract; later plants append, never rename):
/// `t_s`; per vehicle i: `p_north_i, p_east_i, bhat_north_i, bhat_east_i, u_north_i, u_east_i,
/// engaged_i`; `V`; `d_i_j` for LoggedPairs(); per vehicle: `vref_north_i, vref_east_i,
/// bias_rate_i` (empty until known), `b_north_i, b_east_i` (true bias); per edge j (teams of up to
/// 10): `enorm_j`; then the plant's ExtraColumnNames(); then, only when the scenario's team has a
/// safety stage (issue 14), per vehicle `safety_active_i` (1: a barrier row was active). u is u_sent, the command after bias
/// compensation. Rows are flushed to "<path>.partial" as the run goes and renamed at the end.
class TimeseriesRecorder final : public StepObserver {
 public:
  TimeseriesRecorder(const std::string& path, const Scenario& scenario, const Plant& plant);

  void OnStep(const StepView& view) override;
  void OnFinish(const StepView& last, const RunOutcome& outcome) override;

  /// Renames the file into place; call after the run. @throws std::runtime_error on write errors.
  void Commit() { file_.Commit(); }
  long rows_written() const { return rows_; }

  /// A column's last number and its text with the ',' (kept to reuse it when the next row
  /// repeats the number).
  struct ColumnText {
    std::uint64_t bits = 0;
    unsigned char size = 0;  ///< 0: none yet
    char text[kShortestMaxChars] = {};
  };

 private:
  void WriteRow(const StepView& view);

  AtomicFile file_;
  int log_every_;
  std::vector<std::pair<int, int>> pairs_;
  bool per_edge_columns_;
  bool safety_columns_;
  bool network_columns_;  ///< links_up, lambda2 and link_up_j (scenario with a network block)
  long last_logged_step_ = -1;
  long rows_ = 0;
  std::vector<double> extras_;
  std::string line_;
  std::vector<ColumnText> columns_;
};

}  // namespace formsim
