#include "formsim/plants/lagged_plant.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

LaggedPlant::LaggedPlant(const TeamMatrix& initial_positions_ne_m, LaggedParams params)
    : params_(params),
      p_ne_m_(initial_positions_ne_m),
      v_ne_mps_(TeamMatrix::Zero(initial_positions_ne_m.rows(), 2)) {
  params_.Validate();
}

std::optional<PlantFault> LaggedPlant::Step(const TeamMatrix& v_ref_ne_mps, double dt_s) {
  const double tau = params_.velocity_time_constant_s;
  const double a = std::exp(-dt_s / tau);
  TeamMatrix& dv = dv_ne_mps_;  // a member: a step allocates nothing
  dv = v_ne_mps_ - v_ref_ne_mps;
  if (air_ne_mps_.size() == 0) {
    p_ne_m_ += dt_s * v_ref_ne_mps + tau * (1.0 - a) * dv;
  } else {
    p_ne_m_ += dt_s * (v_ref_ne_mps + air_ne_mps_) + tau * (1.0 - a) * dv;  // p_dot = v + w
  }
  v_ne_mps_ = v_ref_ne_mps + a * dv;
  if (!p_ne_m_.allFinite()) return PlantFault{"non-finite position", std::nullopt, "position"};
  return std::nullopt;
}

TeamMatrix LaggedPlant::velocities_ne_mps() const {
  if (air_ne_mps_.size() == 0) return v_ne_mps_;
  return v_ne_mps_ + air_ne_mps_;
}

void LaggedPlant::SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) {
  if (air_velocity_ne_mps.rows() != p_ne_m_.rows() || air_velocity_ne_mps.cols() != 2) {
    throw std::invalid_argument("LaggedPlant::SetAirVelocities: the air velocity must be N x 2");
  }
  air_ne_mps_ = air_velocity_ne_mps;
}

std::vector<std::string> LaggedPlant::ExtraColumnNames() const {
  std::vector<std::string> names;
  for (int i = 1; i <= vehicle_count(); ++i) {
    const std::string s = std::to_string(i);
    names.push_back("v_north_" + s);
    names.push_back("v_east_" + s);
  }
  return names;
}

void LaggedPlant::AppendExtraColumns(std::vector<double>& row) const {
  for (int i = 0; i < vehicle_count(); ++i) {
    row.push_back(v_ne_mps_(i, 0));
    row.push_back(v_ne_mps_(i, 1));
  }
}

}  // namespace formsim
