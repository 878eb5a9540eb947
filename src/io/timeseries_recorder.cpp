#include "formsim/io/timeseries_recorder.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "formsim/core/format.hpp"
#include "formsim/sim/worker_pool.hpp"

namespace formsim {
namespace {

// A block's rows as text, written straight into the block's text buffer, which has room for the
// longest text the block can have (WriteShortest's text, and the fixed-size copies below, may
// scribble a few bytes past a number's end: the buffer keeps that slack too). A number whose bits
// equal that column's in the previous row (a constant bias, say) reuses its text, and so does one
// whose bits equal a number's earlier in the same row (b_hat North and East of the shared-bias
// model, the vehicles' equal bias rates): the row remembers where it wrote its last numbers, in a
// small table indexed by a hash of the bits.
class BlockText {
 public:
  BlockText(char* out, std::vector<TimeseriesRecorder::ColumnText>& columns,
            TimeseriesRecorder::RowSeen& seen)
      : start_(out), cursor_(out), columns_(columns), seen_(seen) {}
  void StartRow() {
    ++seen_.row;
    column_ = 0;
  }
  void Number(double value) {
    TimeseriesRecorder::ColumnText& c = columns_[column_++];
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    if (c.size != 0 && c.bits == bits) {
      // The row before (which may be shorter than the copy when it has few columns). Its text
      // ends in '\n' when it was that row's last cell: the delimiter is this row's own.
      std::memmove(cursor_, start_ + c.offset, kCopy);
      c.offset = static_cast<std::uint32_t>(cursor_ - start_);
      cursor_ += c.size;
      cursor_[-1] = ',';
      return;
    }
    TimeseriesRecorder::RowSeen::Entry& e =
        seen_.entries[(bits * 0x9e3779b97f4a7c15ull) >> (64 - TimeseriesRecorder::RowSeen::kBits)];
    char* end;
    if (e.row == seen_.row && e.bits == bits) {
      // Earlier in this row: it ends at or before the cursor, and the fixed-size copy may reach
      // into what it copies, so memmove (which, for a constant size, loads before it stores).
      std::memmove(cursor_, start_ + e.offset, kCopy);
      end = cursor_ + e.size;
    } else {
      end = WriteShortest(cursor_, value);
      *end++ = ',';
      e = {bits, seen_.row, static_cast<std::uint32_t>(cursor_ - start_),
           static_cast<std::uint32_t>(end - cursor_)};
    }
    // Where the text is, not a copy of it: a copy read back at once would wait for the stores
    // just made (the loads span several of them, so they cannot be forwarded).
    c.bits = bits;
    c.offset = static_cast<std::uint32_t>(cursor_ - start_);
    c.size = static_cast<std::uint32_t>(end - cursor_);
    cursor_ = end;
  }
  void Text(const char* text, size_t size) {
    std::memcpy(cursor_, text, size);
    cursor_ += size;
  }
  /// An empty cell (an optional number that is absent): its ',' alone. It keeps its column, so
  /// that a column's cached text is the same cell's in every row.
  void Empty() {
    ++column_;
    *cursor_++ = ',';
  }
  /// Replaces the row's last ',' by '\n'.
  void EndRow() { cursor_[-1] = '\n'; }
  size_t size() const { return static_cast<size_t>(cursor_ - start_); }

  /// A number's text with its ',' (at most 24 + 1 characters), copied with a fixed size.
  static constexpr size_t kCopy = 32;

 private:
  char* start_;
  char* cursor_;
  std::vector<TimeseriesRecorder::ColumnText>& columns_;
  TimeseriesRecorder::RowSeen& seen_;
  size_t column_ = 0;
};

// A cell of a row's tail in a block: its kind, then its value.
enum class TailKind { kNumber = 0, kFlag = 1, kEmpty = 2 };
void TailNumber(std::vector<double>& row, double x) {
  row.push_back(static_cast<double>(TailKind::kNumber));
  row.push_back(x);
}
void TailFlag(std::vector<double>& row, bool on) {
  row.push_back(static_cast<double>(TailKind::kFlag));
  row.push_back(on ? 1.0 : 0.0);
}
void TailEmpty(std::vector<double>& row) {
  row.push_back(static_cast<double>(TailKind::kEmpty));
  row.push_back(0.0);
}

// Runs @p work with @p lock released and keeps its exception in @p first_error (held under the
// lock) unless one is there already. After an error, work is skipped: the blocks only go through,
// so that no thread waits for ever, and Commit() rethrows the first error.
template <typename Work>
void Unlocked(std::unique_lock<std::mutex>& lock, std::exception_ptr& first_error, Work&& work) {
  const bool failed = first_error != nullptr;
  lock.unlock();
  std::exception_ptr error;
  if (!failed) {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
  }
  lock.lock();
  if (error && !first_error) first_error = error;
}

// Whether this process may run on 2 CPUs or more (its affinity mask, not the machine's count).
bool TwoCpusOrMore() { return AvailableCpuCount() >= 2; }

// Which columns a row has besides the per-vehicle ones (fixed for a run).
struct RowShape {
  const std::vector<std::pair<int, int>>& pairs;
  bool per_edge_columns;
  bool network_columns;
  bool safety_columns;
  int law_columns;
  bool wind_columns;
};

// The formation law's columns (FormationLawStage): 3 under the distance or bearing law or with
// motion, 3 more with motion; none otherwise, so that other runs keep their columns.
int LawColumns(const Scenario& scenario) {
  const bool stage = scenario.team.law != FormationLawKind::kDisplacement || scenario.motion;
  return (stage ? 3 : 0) + (scenario.motion ? 3 : 0);
}

double MaxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

// A step's row of timeseries.csv, cell by cell in column order, handed to @p out: Number, Flag
// and Optional (an empty cell when absent) for the fixed part, then BeginTail() and TailNumber,
// TailFlag, TailEmpty for the cells after the per-vehicle block (edge norms, network, the plant's
// extras, safety flags), then EndRow(). The file (BlockRow) and the in-memory table (TableRow)
// both read the row from here. @p extras is scratch space for the plant's extra columns.
template <typename Out>
void VisitRow(const StepView& v, const RowShape& shape, std::vector<double>& extras, Out& out) {
  const FormationTeam& team = v.team;
  const TeamMatrix& p = v.plant.positions_ne_m();
  const TeamMatrix& bhat = team.bias_estimates_ne_mps();
  const TeamMatrix& u = team.u_sent_ne_mps();
  const int n = team.vehicle_count();
  out.Number(v.t_s);
  for (int i = 0; i < n; ++i) {
    out.Number(p(i, 0));
    out.Number(p(i, 1));
    out.Number(bhat(i, 0));
    out.Number(bhat(i, 1));
    out.Number(u(i, 0));
    out.Number(u(i, 1));
    out.Flag(team.engaged(i));
  }
  out.Number(team.lyapunov_m2());
  for (const auto& [a, b] : shape.pairs) out.Number((p.row(a) - p.row(b)).norm());
  for (int i = 0; i < n; ++i) {
    out.Number(v.v_ref_ne_mps(i, 0));
    out.Number(v.v_ref_ne_mps(i, 1));
    out.Optional(team.bias_rate_mps2(i));
    out.Number(v.true_biases_ne_mps(i, 0));
    out.Number(v.true_biases_ne_mps(i, 1));
  }
  out.BeginTail();
  if (shape.per_edge_columns) {
    const TeamMatrix& e = team.edge_errors_ne_m();
    for (int j = 0; j < e.rows(); ++j) out.TailNumber(e.row(j).norm());
  }
  if (shape.network_columns && team.network()) {
    const Network& net = *team.network();
    out.TailNumber(static_cast<double>(net.links_up()));
    if (const auto l2 = net.lambda2()) {
      out.TailNumber(*l2);
    } else {
      out.TailEmpty();
    }
    if (shape.per_edge_columns) {
      for (int j = 0; j < net.graph().edge_count(); ++j) out.TailFlag(net.link_up(j));
    }
  }
  extras.clear();
  v.plant.AppendExtraColumns(extras);
  for (double x : extras) out.TailNumber(x);
  if (shape.safety_columns) {
    // Before the first Command() of a stage-less team the filter is absent: 0 for everyone.
    const SafetyFilter* f = team.safety_filter();
    for (int i = 0; i < n; ++i) out.TailFlag(f != nullptr && f->active()[static_cast<size_t>(i)] != 0);
  }
  if (const FormationLawStage* stage = team.law_stage(); stage != nullptr && shape.law_columns > 0) {
    out.TailNumber(MaxOf(stage->errors().distance_m));
    out.TailNumber(MaxOf(stage->errors().bearing_rad));
    out.TailNumber(stage->shape_error_m());
    if (shape.law_columns > 3) {
      out.TailNumber(stage->reference_position_ne_m()(0));
      out.TailNumber(stage->reference_position_ne_m()(1));
      out.TailNumber(stage->centroid_error_ne_m().norm());
    }
  }
  if (shape.wind_columns) {
    for (int i = 0; i < n; ++i) {
      out.TailNumber(v.wind_ne_mps(i, 0));
      out.TailNumber(v.wind_ne_mps(i, 1));
    }
  }
  out.EndRow();
}

// A row into a recorder's block, in the layout Format() reads: the fixed slots (an optional as
// a presence flag and a number), then the tail's cell count and a (kind, value) pair per cell.
struct BlockRow {
  std::vector<double>& row;
  std::size_t tail_at = 0;
  void Number(double x) { row.push_back(x); }
  void Flag(bool on) { row.push_back(on ? 1.0 : 0.0); }
  void Optional(const std::optional<double>& x) {
    row.push_back(x ? 1.0 : 0.0);
    row.push_back(x ? *x : 0.0);
  }
  void BeginTail() {
    tail_at = row.size();
    row.push_back(0.0);
  }
  void TailNumber(double x) { formsim::TailNumber(row, x); }
  void TailFlag(bool on) { formsim::TailFlag(row, on); }
  void TailEmpty() { formsim::TailEmpty(row); }
  void EndRow() { row[tail_at] = static_cast<double>((row.size() - tail_at - 1) / 2); }
};

// A row appended to the in-memory table's columns: a flag as 0/1, an empty cell as NaN.
struct TableRow {
  std::vector<std::vector<double>>& columns;
  std::size_t column = 0;
  void Number(double x) { columns[column++].push_back(x); }
  void Flag(bool on) { Number(on ? 1.0 : 0.0); }
  void Optional(const std::optional<double>& x) {
    Number(x ? *x : std::numeric_limits<double>::quiet_NaN());
  }
  void BeginTail() {}
  void TailNumber(double x) { Number(x); }
  void TailFlag(bool on) { Flag(on); }
  void TailEmpty() { Number(std::numeric_limits<double>::quiet_NaN()); }
  void EndRow() {
    if (column != columns.size()) {
      throw std::logic_error("timeseries row of " + std::to_string(column) + " cells, header of " +
                             std::to_string(columns.size()));
    }
  }
};

}  // namespace

std::vector<std::pair<int, int>> LoggedPairs(const Scenario& scenario) {
  const int n = static_cast<int>(scenario.vehicles.size());
  std::vector<std::pair<int, int>> pairs;
  if (n <= 10) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    }
  } else {
    for (const auto& [tail, head] : scenario.edges) {
      pairs.emplace_back(std::min(tail, head) - 1, std::max(tail, head) - 1);
    }
  }
  return pairs;
}

std::vector<std::string> TimeseriesColumnNames(const Scenario& scenario, const Plant& plant) {
  const int n = static_cast<int>(scenario.vehicles.size());
  const bool per_edge_columns = scenario.vehicles.size() <= 10;
  std::vector<std::string> h = {"t_s"};
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i);
    for (const char* c : {"p_north_", "p_east_", "bhat_north_", "bhat_east_", "u_north_", "u_east_",
                          "engaged_"}) {
      h.push_back(c + s);
    }
  }
  h.push_back("V");
  for (const auto& [a, b] : LoggedPairs(scenario)) {
    h.push_back("d_" + std::to_string(a + 1) + "_" + std::to_string(b + 1));
  }
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i);
    for (const char* c : {"vref_north_", "vref_east_", "bias_rate_", "b_north_", "b_east_"}) {
      h.push_back(c + s);
    }
  }
  if (per_edge_columns) {
    for (size_t j = 1; j <= scenario.edges.size(); ++j) h.push_back("enorm_" + std::to_string(j));
  }
  if (scenario.network.has_value()) {  // only with a network block (runs without one keep their columns)
    h.push_back("links_up");
    h.push_back("lambda2");
    if (per_edge_columns) {
      for (size_t j = 1; j <= scenario.edges.size(); ++j) h.push_back("link_up_" + std::to_string(j));
    }
  }
  for (const std::string& c : plant.ExtraColumnNames()) h.push_back(c);
  // Only with the safety stage, so that a run without it writes the same file as before.
  if (scenario.team.safety.has_value()) {
    for (int i = 1; i <= n; ++i) h.push_back("safety_active_" + std::to_string(i));
  }
  // Only under another law or with motion, likewise.
  const int law_columns = LawColumns(scenario);
  const char* const law_names[] = {"law_distance_error_max_m", "law_bearing_error_max_rad",
                                   "law_shape_error_m", "ref_north_m", "ref_east_m",
                                   "centroid_error_m"};
  for (int c = 0; c < law_columns; ++c) h.push_back(law_names[c]);
  // Only with a wind block, likewise: the air's velocity at each vehicle, w(t_k).
  if (scenario.wind) {
    for (int i = 1; i <= n; ++i) {
      h.push_back("wind_north_" + std::to_string(i));
      h.push_back("wind_east_" + std::to_string(i));
    }
  }
  return h;
}

TimeseriesRecorder::TimeseriesRecorder(const std::string& path, const Scenario& scenario,
                                       const Plant& plant)
    : TimeseriesRecorder(path, scenario, plant, TwoCpusOrMore()) {}

TimeseriesRecorder::TimeseriesRecorder(const std::string& path, const Scenario& scenario,
                                       const Plant& plant, bool writer_thread)
    : file_(path, 1 << 16),  // 64 KiB blocks: a 400 s report run writes 2.9 MB
      log_every_(scenario.output.log_every),
      pairs_(LoggedPairs(scenario)),
      per_edge_columns_(scenario.vehicles.size() <= 10),
      safety_columns_(scenario.team.safety.has_value()),
      network_columns_(scenario.network.has_value()),
      law_columns_(LawColumns(scenario)),
      wind_columns_(scenario.wind.has_value()) {
  const int n = static_cast<int>(scenario.vehicles.size());
  {
    std::string h;
    for (const std::string& name : TimeseriesColumnNames(scenario, plant)) {
      if (!h.empty()) h += ',';
      h += name;
    }
    file_.stream() << h << '\n';
  }
  const std::vector<std::string> extra_names = plant.ExtraColumnNames();

  // The row's layout, in WriteRow's order.
  slots_.push_back(Slot::kNumber);  // t_s
  for (int i = 0; i < n; ++i) {
    slots_.insert(slots_.end(), 6, Slot::kNumber);
    slots_.push_back(Slot::kFlag);
  }
  slots_.insert(slots_.end(), 1 + pairs_.size(), Slot::kNumber);  // V, d_i_j
  for (int i = 0; i < n; ++i) {
    slots_.insert(slots_.end(), 2, Slot::kNumber);
    slots_.push_back(Slot::kOptional);
    slots_.insert(slots_.end(), 2, Slot::kNumber);
  }
  // Each row: the fixed slots (an optional takes two doubles), then the tail: a count and a
  // (kind, value) pair per cell (edge norms, network columns, the plant's extras, safety flags).
  const std::size_t edges = scenario.edges.size();
  const std::size_t tail_cells = edges + (network_columns_ ? 2 + edges : 0) + extra_names.size() +
                                 (safety_columns_ ? static_cast<std::size_t>(n) : 0) +
                                 static_cast<std::size_t>(law_columns_) +
                                 (wind_columns_ ? 2 * static_cast<std::size_t>(n) : 0);
  const std::size_t row_doubles = slots_.size() + static_cast<std::size_t>(n) + 1 + 2 * tail_cells;
  // 4096 doubles a block (about 75 rows of the report): small enough that the ring and its texts
  // touch few pages (the report run faults 417 pages, against 765 with 16384), large enough that
  // handing blocks over costs little.
  block_fill_ = std::max<std::size_t>(1 << 12, 4 * row_doubles);
  const std::size_t slots = writer_thread ? kBlocks : 1;
  blocks_.resize(slots);
  for (Block& b : blocks_) b.reserve(block_fill_ + 4 * row_doubles);
  current_ = &blocks_[0];
  extras_.reserve(extra_names.size());
  // The formatters' buffers at their final size now, so that nothing allocates while the run
  // goes: a row's text is at most its numbers' longest texts, and a block is handed over at the
  // row that takes it to block_fill_ doubles (a row holds slots_.size() + 1 at least).
  // A row has at most row_doubles numbers (its column caches), and a block's text at most 26
  // characters per double it holds (a number's 24 and its ',', or a flag's 2 from one double; an
  // optional or a tail cell takes two), plus the slack its fixed-size writes need. The buffers are
  // not initialised, so only the pages a run writes are touched.
  for (Formatter* f : {&writer_formatter_, &stepper_formatter_}) f->columns.resize(row_doubles);
  text_capacity_ = (block_fill_ + 4 * row_doubles) * 26 + 2 * kShortestMaxChars;
  texts_.resize(slots);
  for (Text& t : texts_) t.data.reset(new char[text_capacity_]);
  states_.assign(slots, BlockState::kFilling);
  if (writer_thread) {
    writer_ = std::thread([this] { WriterLoop(); });
  }
}

TimeseriesRecorder::~TimeseriesRecorder() { StopWriter(); }

void TimeseriesRecorder::StopWriter() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_writer_.notify_one();
  writer_.join();
}

void TimeseriesRecorder::FormatBlock(std::size_t seq, Formatter& formatter,
                                     std::unique_lock<std::mutex>& lock) {
  const std::size_t slot = seq % kBlocks;
  states_[slot] = BlockState::kFormatting;
  Unlocked(lock, error_, [&] { Format(blocks_[slot], formatter, texts_[slot]); });
  states_[slot] = BlockState::kFormatted;
  wake_writer_.notify_one();
  wake_stepper_.notify_one();
}

bool TimeseriesRecorder::Help(std::unique_lock<std::mutex>& lock) {
  for (std::size_t seq = produced_; seq > consumed_; --seq) {
    if (states_[(seq - 1) % kBlocks] == BlockState::kFilled) {
      FormatBlock(seq - 1, stepper_formatter_, lock);
      return true;
    }
  }
  return false;
}

void TimeseriesRecorder::WriterLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  // The oldest handed-over block nobody has taken, if any.
  const auto oldest_filled = [this] {
    for (std::size_t seq = consumed_; seq < produced_; ++seq) {
      if (states_[seq % kBlocks] == BlockState::kFilled) return seq;
    }
    return produced_;
  };
  for (;;) {
    wake_writer_.wait(lock, [&] {
      return (consumed_ < produced_ && states_[consumed_ % kBlocks] == BlockState::kFormatted) ||
             oldest_filled() < produced_ || (closing_ && consumed_ == produced_);
    });
    if (consumed_ < produced_ && states_[consumed_ % kBlocks] == BlockState::kFormatted) {
      const Text& text = texts_[consumed_ % kBlocks];
      Unlocked(lock, error_, [&] {
        if (!file_.Write(text.data.get(), text.size)) throw WriteError(file_.error());
      });
      states_[consumed_ % kBlocks] = BlockState::kFilling;
      ++consumed_;
      wake_stepper_.notify_one();
    } else if (const std::size_t seq = oldest_filled(); seq < produced_) {
      FormatBlock(seq, writer_formatter_, lock);
    } else {
      return;  // closing, and everything written
    }
  }
}

void TimeseriesRecorder::HandOver() {
  if (!writer_.joinable()) {
    Format(*current_, writer_formatter_, texts_[0]);
    current_->clear();
    // A full disk ends the run here, not at its end.
    if (!file_.Write(texts_[0].data.get(), texts_[0].size)) throw WriteError(file_.error());
    return;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // The writer's error (a full disk, say) ends the run at the next block, not at its end.
    if (error_) std::rethrow_exception(error_);
    states_[produced_ % kBlocks] = BlockState::kFilled;
    ++produced_;
    wake_writer_.notify_one();
    // A free block for the next rows; while there is none, format instead of waiting.
    while (produced_ - consumed_ >= kBlocks) {
      if (!Help(lock)) wake_stepper_.wait(lock);
    }
    current_ = &blocks_[produced_ % kBlocks];
  }
  current_->clear();
}

void TimeseriesRecorder::Format(const Block& b, Formatter& f, Text& text) const {
  for (ColumnText& c : f.columns) c.size = 0;  // the offsets are in another block's text
  BlockText out(text.data.get(), f.columns, f.seen);
  std::size_t k = 0;
  const std::size_t size = b.size();
  while (k < size) {
    out.StartRow();
    for (const Slot slot : slots_) {
      switch (slot) {
        case Slot::kNumber:
          out.Number(b[k++]);
          break;
        case Slot::kFlag:
          out.Text(b[k++] != 0.0 ? "1," : "0,", 2);
          break;
        case Slot::kOptional:
          if (b[k] != 0.0) {
            out.Number(b[k + 1]);
          } else {
            out.Empty();
          }
          k += 2;
          break;
      }
    }
    const auto cells = static_cast<std::size_t>(b[k++]);  // the tail: (kind, value) pairs
    for (std::size_t j = 0; j < cells; ++j, k += 2) {
      switch (static_cast<TailKind>(static_cast<int>(b[k]))) {
        case TailKind::kNumber:
          out.Number(b[k + 1]);
          break;
        case TailKind::kFlag:
          out.Text(b[k + 1] != 0.0 ? "1," : "0,", 2);
          break;
        case TailKind::kEmpty:
          out.Empty();
          break;
      }
    }
    out.EndRow();
  }
  text.size = out.size();
  if (text.size + 2 * kShortestMaxChars > text_capacity_) {  // cannot happen (see the constructor)
    std::abort();
  }
}

void TimeseriesRecorder::Commit() {
  if (!current_->empty()) HandOver();
  if (writer_.joinable()) {  // the last blocks: formatted by both threads
    std::unique_lock<std::mutex> lock(mutex_);
    while (Help(lock)) {
    }
  }
  StopWriter();
  if (error_) std::rethrow_exception(error_);  // the partial file goes with file_
  file_.Commit();
}

void TimeseriesRecorder::WriteRow(const StepView& v) {
  BlockRow out{*current_};
  VisitRow(v, {pairs_, per_edge_columns_, network_columns_, safety_columns_, law_columns_, wind_columns_}, extras_, out);
  ++rows_;
  last_logged_step_ = v.step;
  if (current_->size() >= block_fill_) HandOver();
}

void TimeseriesRecorder::OnStep(const StepView& view) {
  if (view.step % log_every_ == 0) WriteRow(view);
}

void TimeseriesRecorder::OnFinish(const StepView& last, const RunOutcome& /*outcome*/) {
  if (last.step != last_logged_step_) WriteRow(last);
  if (!current_->empty()) HandOver();
  if (!writer_.joinable()) file_.stream().flush();
}

TimeseriesTable::TimeseriesTable(const Scenario& scenario, const Plant& plant)
    : names_(TimeseriesColumnNames(scenario, plant)),
      columns_(names_.size()),
      log_every_(scenario.output.log_every),
      pairs_(LoggedPairs(scenario)),
      per_edge_columns_(scenario.vehicles.size() <= 10),
      network_columns_(scenario.network.has_value()),
      safety_columns_(scenario.team.safety.has_value()),
      law_columns_(LawColumns(scenario)),
      wind_columns_(scenario.wind.has_value()) {}

void TimeseriesTable::Append(const StepView& view) {
  TableRow out{columns_};
  VisitRow(view, {pairs_, per_edge_columns_, network_columns_, safety_columns_, law_columns_, wind_columns_}, extras_, out);
  last_logged_step_ = view.step;
}

void TimeseriesTable::OnStep(const StepView& view) {
  if (view.step % log_every_ == 0) Append(view);
}

void TimeseriesTable::OnFinish(const StepView& last, const RunOutcome& /*outcome*/) {
  if (last.step != last_logged_step_) Append(last);
}

}  // namespace formsim
