#pragma once
/// @file
/// The kinematic model with a first-order velocity lag: `--plant lagged`.

#include <string>
#include <vector>

#include "formsim/sim/lagged_params.hpp"
#include "formsim/sim/plant.hpp"

namespace formsim {

/// The kinematic model with a first-order velocity response, v_dot = (v_ref - v) / tau, the
/// simplest model of the inertia the report blames (section III). Integrated exactly for a
/// set-point held over the step: v(k+1) = v_ref + (v - v_ref) a, a = exp(-dt/tau), and
/// p(k+1) = p + dt v_ref + tau (1 - a) (v - v_ref).
///
/// In moving air v is the velocity through the air (it relaxes to v_ref as before) and the air
/// carries the vehicle: p_dot = v + w, with w(t_k) held over the step (SetAirVelocities), so
/// p(k+1) gains dt w. The wind enters after the lag, where the report's bias (inside v_ref)
/// enters before it. velocities_ne_mps() is the velocity over the ground, v + w; the extra
/// columns v_north_i, v_east_i are v.
class LaggedPlant final : public Plant {
 public:
  LaggedPlant(const TeamMatrix& initial_positions_ne_m, LaggedParams params);

  std::string name() const override { return "lagged"; }
  int vehicle_count() const override { return static_cast<int>(p_ne_m_.rows()); }
  const TeamMatrix& positions_ne_m() const override { return p_ne_m_; }
  TeamMatrix velocities_ne_mps() const override;
  std::optional<PlantFault> Step(const TeamMatrix& v_ref_ne_mps, double dt_s) override;
  void SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) override;
  std::vector<std::string> ExtraColumnNames() const override;
  void AppendExtraColumns(std::vector<double>& row) const override;

 private:
  LaggedParams params_;
  TeamMatrix p_ne_m_;
  TeamMatrix v_ne_mps_;
  TeamMatrix dv_ne_mps_;  ///< scratch of Step(): v - v_ref
  TeamMatrix air_ne_mps_;  ///< w; empty until set (still air)
};

}  // namespace formsim
