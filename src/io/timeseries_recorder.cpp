#include "formsim/io/timeseries_recorder.hpp"

#include <charconv>

namespace formsim {
namespace {

void Append(std::string& line, double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  line.append(buf, r.ptr);
  line.push_back(',');
}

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
    : file_(path),
      log_every_(scenario.output.log_every),
      pairs_(LoggedPairs(scenario)),
      per_edge_columns_(scenario.vehicles.size() <= 10),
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
  file_.stream() << h << '\n';
}

void TimeseriesRecorder::WriteRow(const StepView& v) {
  const FormationTeam& team = v.team;
  const TeamMatrix& p = v.plant.positions_ne_m();
  const TeamMatrix& bhat = team.bias_estimates_ne_mps();
  const TeamMatrix& u = team.u_sent_ne_mps();
  const int n = team.vehicle_count();
  line_.clear();
  Append(line_, v.t_s);
  for (int i = 0; i < n; ++i) {
    Append(line_, p(i, 0));
    Append(line_, p(i, 1));
    Append(line_, bhat(i, 0));
    Append(line_, bhat(i, 1));
    Append(line_, u(i, 0));
    Append(line_, u(i, 1));
    line_.append(team.engaged(i) ? "1," : "0,");
  }
  Append(line_, team.lyapunov_m2());
  for (const auto& [a, b] : pairs_) Append(line_, (p.row(a) - p.row(b)).norm());
  for (int i = 0; i < n; ++i) {
    Append(line_, v.v_ref_ne_mps(i, 0));
    Append(line_, v.v_ref_ne_mps(i, 1));
    if (const auto rate = team.bias_rate_mps2(i)) {
      Append(line_, *rate);
    } else {
      line_.push_back(',');
    }
    Append(line_, v.true_biases_ne_mps(i, 0));
    Append(line_, v.true_biases_ne_mps(i, 1));
  }
  if (per_edge_columns_) {
    const TeamMatrix& e = team.edge_errors_ne_m();
    for (int j = 0; j < e.rows(); ++j) Append(line_, e.row(j).norm());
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
  for (double x : extras_) Append(line_, x);
  line_.back() = '\n';
  file_.stream() << line_;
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
