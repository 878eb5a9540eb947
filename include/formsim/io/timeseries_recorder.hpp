#pragma once
/// @file
/// timeseries.csv: one row every `output.log_every` steps, and always the last instant.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "formsim/core/format.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

/// Pairs whose distance is logged: every pair i < j for teams of up to 10 vehicles, else every
/// edge (smaller id first). 0-based.
std::vector<std::pair<int, int>> LoggedPairs(const Scenario& scenario);

/// The columns of timeseries.csv for @p scenario on @p plant, in order (its header's names; see
/// TimeseriesRecorder).
std::vector<std::string> TimeseriesColumnNames(const Scenario& scenario, const Plant& plant);

/// Writes timeseries.csv. Columns (a contract; later plants append, never rename):
/// `t_s`; per vehicle i: `p_north_i, p_east_i, bhat_north_i, bhat_east_i, u_north_i, u_east_i,
/// engaged_i`; `V`; `d_i_j` for LoggedPairs(); per vehicle: `vref_north_i, vref_east_i,
/// bias_rate_i` (empty until known), `b_north_i, b_east_i` (true bias); per edge j (teams of up to
/// 10): `enorm_j`; then the plant's ExtraColumnNames(); then, only when the scenario's team has a
/// safety stage, per vehicle `safety_active_i` (1: a barrier row was active); then the formation
/// law's columns (another law or motion); then, only with a wind block, per vehicle
/// `wind_north_i, wind_east_i` (w(t_k), the air's velocity at the vehicle, m/s). u is u_sent, the
/// command after bias compensation. Rows are flushed to "<path>.partial" as the run goes and renamed at the end.
///
/// The stepping thread only copies a row's numbers into a block of doubles; the text is made
/// from full blocks by a writer thread (when the process may use 2 CPUs or more; else by the
/// stepping thread itself, from the same blocks), so that formatting overlaps the loop. The bytes
/// are the same either way. Until Commit() has joined the writer and renamed the file, it is
/// "<path>.partial".
class TimeseriesRecorder final : public StepObserver {
 public:
  TimeseriesRecorder(const std::string& path, const Scenario& scenario, const Plant& plant);
  /// As above; @p writer_thread false formats on the calling thread (the 1-CPU path).
  TimeseriesRecorder(const std::string& path, const Scenario& scenario, const Plant& plant,
                     bool writer_thread);
  ~TimeseriesRecorder() override;
  TimeseriesRecorder(const TimeseriesRecorder&) = delete;
  TimeseriesRecorder& operator=(const TimeseriesRecorder&) = delete;

  /// @throws std::runtime_error naming the file once a write has failed (a full disk, a
  ///         file-size limit), at the first block handed over after it.
  void OnStep(const StepView& view) override;
  void OnFinish(const StepView& last, const RunOutcome& outcome) override;

  /// Waits for the writer, then renames the file into place; call after the run.
  /// @throws std::runtime_error on write errors.
  void Commit();
  long rows_written() const { return rows_; }
  /// Whether the text is made on a writer thread.
  bool threaded() const { return writer_.joinable(); }

  /// A column's last number and where its text with the ',' is in the block's text (to reuse it
  /// when the next row repeats the number; a block's first row has none).
  struct ColumnText {
    std::uint64_t bits = 0;
    std::uint32_t offset = 0;
    std::uint32_t size = 0;  ///< 0: none yet
  };
  /// Where the row being written has its last numbers' texts (offsets in the block's text), to reuse one
  /// when a number comes again in the same row.
  struct RowSeen {
    static constexpr int kBits = 4;  ///< 16 entries
    struct Entry {
      std::uint64_t bits = 0;
      std::uint64_t row = 0;  ///< 0: never; a row's entries are those with its number
      std::uint32_t offset = 0;
      std::uint32_t size = 0;
    };
    std::uint64_t row = 0;
    Entry entries[1 << kBits];
  };

 private:
  /// How a row's slots become text: a number; a 0/1 flag; a presence flag then a number (empty
  /// cell when absent). The plant's extras follow as a count, then that many numbers.
  enum class Slot : unsigned char { kNumber, kFlag, kOptional };
  using Block = std::vector<double>;
  /// A ring slot's state: being filled by the stepping thread (or free), handed over, being
  /// formatted (by either thread), formatted and waiting to be written in order.
  enum class BlockState : unsigned char { kFilling, kFilled, kFormatting, kFormatted };
  /// One formatting thread's memory: the texts it may reuse.
  struct Formatter {
    std::vector<ColumnText> columns;
    RowSeen seen;
  };
  /// A block's text: text_capacity_ characters, not initialised; size of them written.
  struct Text {
    std::unique_ptr<char[]> data;
    std::size_t size = 0;
  };

  void WriteRow(const StepView& view);
  void HandOver();  // the current block to the writer (or formats and writes it, unthreaded)
  void Format(const Block& block, Formatter& formatter, Text& text) const;
  /// Formats block number @p seq (kFilled) with @p formatter; @p lock is held on entry and exit,
  /// released while formatting.
  void FormatBlock(std::size_t seq, Formatter& formatter, std::unique_lock<std::mutex>& lock);
  /// The stepping thread formats the newest handed-over block nobody has taken, if any, instead
  /// of waiting for the writer; false if there was none.
  bool Help(std::unique_lock<std::mutex>& lock);
  void WriterLoop();
  void StopWriter();

  AtomicFile file_;
  int log_every_;
  std::vector<std::pair<int, int>> pairs_;
  bool per_edge_columns_;
  bool safety_columns_;
  bool network_columns_;  ///< links_up, lambda2 and link_up_j (scenario with a network block)
  int law_columns_;  ///< 3 under another law (law_* columns), 6 with motion (and ref_*, centroid)
  bool wind_columns_;  ///< wind_north_i, wind_east_i (scenario with a wind block)
  long last_logged_step_ = -1;
  long rows_ = 0;
  std::vector<double> extras_;
  std::vector<Slot> slots_;  // the fixed part of a row
  std::size_t block_fill_ = 0;  // doubles after which a block is handed over
  // A ring of blocks, numbered in the order they are handed over: the stepping thread fills
  // blocks_[produced_ % kBlocks] (free while produced_ - consumed_ < kBlocks). Each handed-over
  // block is formatted into texts_[its slot] by the writer (oldest first) or, when the ring is
  // full or the run is over, by the stepping thread (newest first); the writer writes the texts
  // in order, consumed_ being the number written.
  static constexpr std::size_t kBlocks = 4;
  std::vector<Block> blocks_;
  std::vector<Text> texts_;
  std::size_t text_capacity_ = 0;  // a full block's longest text, with slack
  Block* current_ = nullptr;  // stepping thread
  std::mutex mutex_;          // guards the members below, to error_
  std::condition_variable wake_writer_;
  std::condition_variable wake_stepper_;
  std::vector<BlockState> states_;
  std::size_t produced_ = 0;
  std::size_t consumed_ = 0;
  bool closing_ = false;
  std::exception_ptr error_;  // a formatter's or the file's, rethrown by Commit()
  Formatter writer_formatter_;   // the writer thread's (and the unthreaded recorder's)
  Formatter stepper_formatter_;  // the stepping thread's, when it helps
  std::thread writer_;
};

/// The timeseries kept in memory instead of a file: the rows of timeseries.csv (every
/// `output.log_every` steps, and always the last instant) with its columns, one vector of doubles
/// per column: a number as the file holds it (the file's text is its shortest round-trip
/// decimal), a 0/1 flag as 0.0/1.0, an empty cell as NaN.
class TimeseriesTable final : public StepObserver {
 public:
  TimeseriesTable(const Scenario& scenario, const Plant& plant);

  void OnStep(const StepView& view) override;
  void OnFinish(const StepView& last, const RunOutcome& outcome) override;

  /// The column names, as in the file's header.
  const std::vector<std::string>& names() const { return names_; }
  /// columns()[j] holds column names()[j], one value per row (callers may move them out).
  std::vector<std::vector<double>>& columns() { return columns_; }

 private:
  void Append(const StepView& view);

  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  int log_every_;
  std::vector<std::pair<int, int>> pairs_;
  bool per_edge_columns_;
  bool network_columns_;
  bool safety_columns_;
  int law_columns_;
  bool wind_columns_;
  long last_logged_step_ = -1;
  std::vector<double> extras_;
};

}  // namespace formsim
