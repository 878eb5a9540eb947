#include "formsim/io/timeseries_recorder.hpp"

#include <cstdint>
#include <cstring>

#include "formsim/core/format.hpp"

namespace formsim {
namespace {

// One row's text, built in a buffer that keeps room for the next number (WriteShortest writes
// its std::to_chars text with a few stores; the buffer grows only in the first rows). A number
// whose bits equal that column's in the previous row (a constant bias, say) reuses its text.
class RowText {
 public:
  RowText(std::string& buffer, std::vector<TimeseriesRecorder::ColumnText>& columns)
      : buffer_(buffer), cursor_(buffer.data()), columns_(columns) {}
  void Number(double value) {
    Reserve();
    if (column_ == columns_.size()) columns_.emplace_back();
    TimeseriesRecorder::ColumnText& c = columns_[column_++];
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    if (c.size != 0 && c.bits == bits) {
      std::memcpy(cursor_, c.text, sizeof(c.text));
      cursor_ += c.size;
      return;
    }
    char* end = WriteShortest(cursor_, value);
    *end++ = ',';
    c.bits = bits;
    c.size = static_cast<unsigned char>(end - cursor_);
    std::memcpy(c.text, cursor_, c.size);
    cursor_ = end;
  }
  void Text(const char* text, size_t size) {
    Reserve();
    std::memcpy(cursor_, text, size);
    cursor_ += size;
  }
  /// Replaces the last ',' by '\n'; returns the row's length.
  size_t End() {
    cursor_[-1] = '\n';
    return static_cast<size_t>(cursor_ - buffer_.data());
  }

 private:
  void Reserve() {
    const size_t used = static_cast<size_t>(cursor_ - buffer_.data());
    if (buffer_.size() - used < kShortestMaxChars + 2) {
      buffer_.resize(2 * buffer_.size() + 2 * kShortestMaxChars);
      cursor_ = buffer_.data() + used;
    }
  }
  std::string& buffer_;
  char* cursor_;
  std::vector<TimeseriesRecorder::ColumnText>& columns_;
  size_t column_ = 0;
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

TimeseriesRecorder::TimeseriesRecorder(const std::string& path, const Scenario& scenario,
                                       const Plant& plant)
    : file_(path, 1 << 16),  // 64 KiB blocks: a 400 s report run writes 2.9 MB
      log_every_(scenario.output.log_every),
      pairs_(LoggedPairs(scenario)),
      per_edge_columns_(scenario.vehicles.size() <= 10),
      safety_columns_(scenario.team.safety.has_value()),
      network_columns_(scenario.network.has_value()) {
  const int n = static_cast<int>(scenario.vehicles.size());
  std::string h = "t_s";
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i);
    for (const char* c : {"p_north_", "p_east_", "bhat_north_", "bhat_east_", "u_north_", "u_east_",
                          "engaged_"}) {
      h += ",";
      h += c + s;
    }
  }
  h += ",V";
  for (const auto& [a, b] : pairs_) h += ",d_" + std::to_string(a + 1) + "_" + std::to_string(b + 1);
  for (int i = 1; i <= n; ++i) {
    const std::string s = std::to_string(i);
    for (const char* c : {"vref_north_", "vref_east_", "bias_rate_", "b_north_", "b_east_"}) {
      h += ",";
      h += c + s;
    }
  }
  if (per_edge_columns_) {
    for (size_t j = 1; j <= scenario.edges.size(); ++j) h += ",enorm_" + std::to_string(j);
  }
  if (network_columns_) {  // only with a network block (runs without one keep their columns)
    h += ",links_up,lambda2";
    if (per_edge_columns_) {
      for (size_t j = 1; j <= scenario.edges.size(); ++j) h += ",link_up_" + std::to_string(j);
    }
  }
  for (const std::string& c : plant.ExtraColumnNames()) h += "," + c;
  // Only with the safety stage, so that a run without it writes the same file as before.
  if (safety_columns_) {
    for (int i = 1; i <= n; ++i) h += ",safety_active_" + std::to_string(i);
  }
  file_.stream() << h << '\n';
}

void TimeseriesRecorder::WriteRow(const StepView& v) {
  const FormationTeam& team = v.team;
  const TeamMatrix& p = v.plant.positions_ne_m();
  const TeamMatrix& bhat = team.bias_estimates_ne_mps();
  const TeamMatrix& u = team.u_sent_ne_mps();
  const int n = team.vehicle_count();
  RowText row(line_, columns_);
  row.Number(v.t_s);
  for (int i = 0; i < n; ++i) {
    row.Number(p(i, 0));
    row.Number(p(i, 1));
    row.Number(bhat(i, 0));
    row.Number(bhat(i, 1));
    row.Number(u(i, 0));
    row.Number(u(i, 1));
    row.Text(team.engaged(i) ? "1," : "0,", 2);
  }
  row.Number(team.lyapunov_m2());
  for (const auto& [a, b] : pairs_) row.Number((p.row(a) - p.row(b)).norm());
  for (int i = 0; i < n; ++i) {
    row.Number(v.v_ref_ne_mps(i, 0));
    row.Number(v.v_ref_ne_mps(i, 1));
    if (const auto rate = team.bias_rate_mps2(i)) {
      row.Number(*rate);
    } else {
      row.Text(",", 1);
    }
    row.Number(v.true_biases_ne_mps(i, 0));
    row.Number(v.true_biases_ne_mps(i, 1));
  }
  if (per_edge_columns_) {
    const TeamMatrix& e = team.edge_errors_ne_m();
    for (int j = 0; j < e.rows(); ++j) row.Number(e.row(j).norm());
  }
  if (network_columns_ && team.network()) {
    const Network& net = *team.network();
    Append(line_, static_cast<double>(net.links_up()));
    if (const auto l2 = net.lambda2()) {
      Append(line_, *l2);
    } else {
      line_.push_back(',');
    }
    if (per_edge_columns_) {
      for (int j = 0; j < net.graph().edge_count(); ++j) line_.append(net.link_up(j) ? "1," : "0,");
    }
  }
  extras_.clear();
  v.plant.AppendExtraColumns(extras_);
  for (double x : extras_) row.Number(x);
  if (safety_columns_) {
    // Before the first Command() of a stage-less team the filter is absent: 0 for everyone.
    const SafetyFilter* f = team.safety_filter();
    for (int i = 0; i < n; ++i) {
      row.Text(f != nullptr && f->active()[static_cast<size_t>(i)] != 0 ? "1," : "0,", 2);
    }
  }
  file_.stream().write(line_.data(), static_cast<std::streamsize>(row.End()));
  ++rows_;
  last_logged_step_ = v.step;
}

void TimeseriesRecorder::OnStep(const StepView& view) {
  if (view.step % log_every_ == 0) WriteRow(view);
}

void TimeseriesRecorder::OnFinish(const StepView& last, const RunOutcome& /*outcome*/) {
  if (last.step != last_logged_step_) WriteRow(last);
  file_.stream().flush();
}

}  // namespace formsim
