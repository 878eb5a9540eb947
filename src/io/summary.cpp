#include "formsim/io/summary.hpp"

#include <algorithm>
#include <cmath>

#include "formsim/io/json_util.hpp"

#include "formsim/io/timeseries_recorder.hpp"
#include "formsim/sim/comparison.hpp"

namespace formsim {
namespace {

nlohmann::json Pair(const Vector2d& v) { return nlohmann::json::array({v(0), v(1)}); }

std::string PairKey(int a, int b) { return std::to_string(a + 1) + "-" + std::to_string(b + 1); }

nlohmann::json Contacts(const std::vector<ContactInterval>& intervals) {
  nlohmann::json list = nlohmann::json::array();
  for (const ContactInterval& c : intervals) {
    list.push_back({{"pair", PairKey(c.first, c.second)},
                    {"start_s", c.start_s},
                    {"end_s", c.end_s},
                    {"min_separation_m", c.min_separation_m},
                    {"min_separation_time_s", c.min_separation_time_s}});
  }
  return list;
}

}  // namespace

nlohmann::json MakeSummary(const Simulation& sim, const RunOutcome& outcome,
                           const RunStatistics& stats) {
  const Scenario& s = sim.scenario();
  const FormationTeam& team = sim.team();
  const Plant& plant = sim.plant();
  const TeamMatrix& p = plant.positions_ne_m();
  const int n = team.vehicle_count();

  nlohmann::json j;
  j["status"] = ToString(outcome.status);
  if (!outcome.message.empty()) j["message"] = outcome.message;
  if (outcome.vehicle) j["diverged_vehicle"] = *outcome.vehicle + 1;
  if (const auto& d = outcome.divergence) {
    // Only for a diverged run: a healthy run's summary keeps its keys.
    j["divergence"] = {{"step", d->step},
                       {"time_s", d->t_s},
                       {"vehicle", d->vehicle ? nlohmann::json(*d->vehicle + 1) : nlohmann::json(nullptr)},
                       {"quantity", d->quantity},
                       {"value", std::isfinite(d->value) ? nlohmann::json(d->value) : nlohmann::json(nullptr)},
                       {"bound", std::isfinite(d->bound) ? nlohmann::json(d->bound) : nlohmann::json(nullptr)}};
  }
  // Per vehicle, only when a vehicle saturated: a run that never did keeps its keys.
  const bool saturated = std::any_of(outcome.saturated_time_s.begin(), outcome.saturated_time_s.end(),
                                     [](double t) { return t > 0.0; });
  j["plant"] = plant.name();
  j["scenario"] = s.name;
  j["sim_time_s"] = outcome.sim_time_s;
  j["wall_time_s"] = outcome.wall_time_s;
  j["steps"] = outcome.steps;
  j["dt_s"] = s.dt_s;
  j["duration_s"] = s.duration_s;

  nlohmann::json vehicles = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const VehicleSpec& spec = s.vehicles[static_cast<size_t>(i)];
    nlohmann::json v;
    v["id"] = spec.id;
    v["engage_time_s"] = OrNull(team.engage_time_s(i));
    v["bias_true_ne_mps"] = Pair(stats.last_true_biases_ne_mps().row(i).transpose());
    v["bias_estimate_final_ne_mps"] = Pair(team.bias_estimates_ne_mps().row(i).transpose());
    v["final_position_ne_m"] = Pair(p.row(i).transpose());
    v["fusions_rejected"] = team.filter(i).fusions_rejected();
    v["mean_nees"] = OrNull(stats.mean_nees(i));
    v["mean_nis"] = OrNull(stats.mean_nis(i));
    const std::optional<Vector2d> engage_error = stats.bias_error_at_engage_ne_mps(i);
    v["bias_error_at_engage_ne_mps"] = engage_error ? Pair(*engage_error) : nlohmann::json(nullptr);
    v["bias_error_at_engage_ratio"] = OrNull(stats.bias_error_at_engage_ratio(i));
    v["peak_bias_error_after_engage_mps"] = OrNull(stats.peak_bias_error_after_engage_mps(i));
    if (saturated) v["saturated_time_s"] = outcome.saturated_time_s[static_cast<size_t>(i)];
    vehicles.push_back(v);
  }
  j["vehicles"] = vehicles;
  j["nees_expected"] = team.filter(0).state_dim();
  j["nis_expected"] = 2;

  const TeamMatrix& reference = team.controller().formation().reference_positions_ne_m();
  nlohmann::json distances = nlohmann::json::object();
  nlohmann::json targets = nlohmann::json::object();
  for (const auto& [a, b] : LoggedPairs(s)) {
    distances[PairKey(a, b)] = (p.row(a) - p.row(b)).norm();
    targets[PairKey(a, b)] = (reference.row(a) - reference.row(b)).norm();
  }
  j["pair_distances_final_m"] = distances;
  j["target_distances_m"] = targets;

  const TeamMatrix e = team.controller().EdgeErrors(p);
  nlohmann::json edge_errors = nlohmann::json::array();
  for (int k = 0; k < e.rows(); ++k) edge_errors.push_back(e.row(k).norm());
  j["edge_errors_final_m"] = edge_errors;
  j["formed_edge_tolerance_m"] = kFormedEdgeTolerance_m;
  j["formed_time_s"] = OrNull(stats.formed_time_s());

  if (const auto c = stats.min_separation()) {
    j["min_separation_m"] = c->distance_m;
    j["min_separation_time_s"] = stats.min_separation_time_s();
    j["min_separation_pair"] = PairKey(c->first, c->second);
  } else {
    j["min_separation_m"] = nullptr;
    j["min_separation_time_s"] = nullptr;
    j["min_separation_pair"] = nullptr;
  }
  // The span the contacts were counted against (that of dynamic.airframe, on every plant);
  // without one (a caller that did not ask for contacts), the plant's own airframe if it has one.
  j["airframe_span_m"] = OrNull(stats.airframe_span_m() ? stats.airframe_span_m()
                                                        : plant.airframe_span_m());
  if (const auto a = plant.airframe_info()) {
    const Eigen::Vector3d& J = a->inertia_diag_kg_m2;
    j["airframe"] = {{"name", a->name},
                     {"source", a->source},
                     {"mass_kg", a->mass_kg},
                     {"inertia_diag_kg_m2", {J.x(), J.y(), J.z()}},
                     {"actuation", a->actuation},
                     {"rotor_count", a->rotor_count},
                     {"span_m", a->span_m}};
    if (!a->rewrites.empty()) j["airframe"]["rewrites"] = a->rewrites;
  }
  j["airframe_contacts"] =
      stats.airframe_span_m() ? Contacts(stats.airframe_contacts()) : nlohmann::json(nullptr);
  const auto touching = stats.plant_contacts();
  j["mujoco_contacts"] = touching ? Contacts(*touching) : nlohmann::json(nullptr);

  nlohmann::json edges = nlohmann::json::array();
  for (const auto& [tail, head] : s.edges) edges.push_back({tail, head});
  j["graph"] = {{"edges", edges}, {"algebraic_connectivity", nullptr}};
  j["controller_gain_per_s"] = s.team.controller.gain_per_s;
  j["predicted_decay_rate_per_s"] = nullptr;
  // The dense eigen-solve is O(N^3): skip it for large teams rather than stall the summary.
  if (n <= 500) {
    const double lambda2 = team.controller().graph().AlgebraicConnectivity();
    j["graph"]["algebraic_connectivity"] = lambda2;
    j["predicted_decay_rate_per_s"] = s.team.controller.gain_per_s * lambda2;
  }
  // The safety stage: what it was asked to keep and how often it acted.
  nlohmann::json safety = {{"enabled", false}};
  if (const auto& sp = s.team.safety) {
    const RunStatistics::SafetyTotals& t = stats.safety();
    safety["enabled"] = true;
    safety["radius_m"] = sp->radius_m;
    safety["lag_time_constant_s"] = sp->lag_time_constant_s;
    safety["lag_margin_m"] = sp->lag_margin_m;
    safety["barrier_radius_m"] = sp->filter.radius_m;
    safety["gain_per_s"] = sp->filter.gain_per_s;
    safety["max_speed_mps"] = OrNull(sp->filter.max_speed_mps);
    safety["active_fraction"] =
        t.vehicle_steps > 0 ? static_cast<double>(t.active_vehicle_steps) / t.vehicle_steps : 0.0;
    safety["min_barrier"] = std::isfinite(t.min_barrier_m2) ? nlohmann::json(t.min_barrier_m2)
                                                            : nlohmann::json(nullptr);
    safety["infeasible_steps"] = t.infeasible_steps;
    safety["infeasible_vehicle_steps"] = t.infeasible_vehicle_steps;
    safety["tie_break_vehicle_steps"] = t.tie_break_vehicle_steps;
  }
  j["safety"] = safety;
  // Only with a network block, so that runs without one keep their summary to the byte.
  if (const auto& net = team.network()) {
    const NetworkParams& np = net->params();
    // Each step k < K stands for [k dt, (k + 1) dt); the last instant reached stands for none.
    const long split_steps = net->steps_disconnected() - (net->connected() ? 0 : 1);
    const double time_disconnected_s = static_cast<double>(std::max(0L, split_steps)) * s.dt_s;
    j["network"] = {{"delay_s", net->delay_used_s()},
                    {"delay_steps", net->delay_steps()},
                    {"delay_applies_to", np.delay_applies_to},
                    {"loss_probability", np.loss_probability},
                    {"range_m", OrNull(np.range_m)},
                    {"range_hysteresis_m", np.range_hysteresis_m},
                    {"seed", np.seed},
                    {"messages_lost", net->messages_lost()},
                    {"min_algebraic_connectivity", OrNull(net->min_lambda2())},
                    {"time_disconnected_s", time_disconnected_s}};
  }
  // Only under the distance or bearing law or with motion, so that other runs keep their summary
  // to the byte. The errors are those of the true final positions against delta(s).
  if (const FormationLawStage* stage = team.law_stage()) {
    LawErrors errors;
    ComputeLawErrors(team.controller().graph(), stage->current_displacements_ne_m(), p, errors);
    auto list = [](const std::vector<double>& v) { return nlohmann::json(v); };
    auto max_of = [](const std::vector<double>& v) {
      return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    };
    const double shape_error = ShapeErrorM(p, reference);
    nlohmann::json law = {{"law", ToString(stage->law())},
                          {"gain", s.team.controller.gain_per_s},
                          {"displacement_errors_final_m", list(errors.displacement_m)},
                          {"distance_errors_final_m", list(errors.distance_m)},
                          {"bearing_errors_final_rad", list(errors.bearing_rad)},
                          {"max_displacement_error_final_m", max_of(errors.displacement_m)},
                          {"max_distance_error_final_m", max_of(errors.distance_m)},
                          {"max_bearing_error_final_rad", max_of(errors.bearing_rad)},
                          {"shape_error_final_m", shape_error}};
    // A flipped realisation (core/formation_laws.hpp, ShapeErrorM): the distance law has every
    // edge's length but the framework is not congruent to the target.
    law["flipped"] = stage->law() == FormationLawKind::kDistance &&
                     max_of(errors.distance_m) <= kFormedEdgeTolerance_m &&
                     shape_error > kFormedEdgeTolerance_m;
    if (const auto& motion = stage->motion()) {
      const Vector2d centroid = p.colwise().mean().transpose();
      const Vector2d velocity = plant.velocities_ne_mps().colwise().mean().transpose();
      law["motion"] = {
          {"start_s", OrNull(stage->motion_start_s())},
          {"leaders", nlohmann::json::array()},
          {"reference_final_ne_m", Pair(stage->reference_position_ne_m())},
          {"reference_velocity_final_ne_mps", Pair(stage->reference_velocity_ne_mps())},
          {"centroid_final_ne_m", Pair(centroid)},
          {"centroid_velocity_final_ne_mps", Pair(velocity)},
          {"centroid_error_final_m",
           stage->motion_start_s() ? (centroid - stage->reference_position_ne_m()).norm() : 0.0},
          {"max_centroid_error_m", stage->max_centroid_error_m()}};
      for (int leader : motion->leaders) law["motion"]["leaders"].push_back(leader + 1);
    }
    j["formation_law"] = law;
  }
  // Only with a wind block, so that runs without one keep their summary to the byte.
  if (const WindField* wind = sim.wind()) {
    const WindParams& wp = wind->params();
    const std::optional<Vector2d> measured = stats.measured_gust_sigma_uv_mps();
    const auto gust = [&](auto value) {
      return wp.gusts ? nlohmann::json(value(*wp.gusts)) : nlohmann::json(nullptr);
    };
    nlohmann::json w = {
        {"model", wp.gusts ? "dryden" : "none"},
        {"mean_ne_mps", Pair(wp.mean_ne_mps)},
        {"sinusoid_amplitude_ne_mps", Pair(wp.sinusoid_amplitude_ne_mps)},
        {"sinusoid_period_s", wp.sinusoid_period_s},
        {"longitudinal_axis_ne", Pair(wind->longitudinal_axis_ne())},
        {"gust_sigma_mps", gust([](const DrydenParams& d) { return d.sigma_mps; })},
        {"gust_length_scale_m", gust([](const DrydenParams& d) { return d.length_scale_m; })},
        {"gust_airspeed_mps", gust([](const DrydenParams& d) { return d.airspeed_mps; })},
        {"gust_sigma_measured_longitudinal_mps", measured ? nlohmann::json((*measured)(0)) : nlohmann::json(nullptr)},
        {"gust_sigma_measured_lateral_mps", measured ? nlohmann::json((*measured)(1)) : nlohmann::json(nullptr)},
        {"correlation", wp.gusts ? nlohmann::json(wp.correlation == GustCorrelation::kShared ? "shared" : "independent")
                                 : nlohmann::json(nullptr)},
        {"seed", wp.gusts ? nlohmann::json(s.wind->gusts->seed) : nlohmann::json(nullptr)}};
    if (plant.name() == "dynamic") {
      w["velocity_reference"] =
          s.dynamic.velocity_reference == VelocityReference::kAir ? "air" : "ground";
    }
    j["wind"] = w;
  }
  j["engagement"] = {{"min_time_s", s.team.engagement.min_time_s},
                     {"bias_rate_threshold_mps2", s.team.engagement.bias_rate_threshold_mps2}};
  return j;
}

}  // namespace formsim
