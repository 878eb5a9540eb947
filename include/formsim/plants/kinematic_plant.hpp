#pragma once
/// @file
/// The report's vehicle model: velocity equals the biased command (eq. 1, assumption 2.1).

#include "formsim/sim/plant.hpp"

namespace formsim {

/// p(k+1) = p(k) + dt v_ref(k), with v_ref = u_sent + b: explicit Euler of eq. 1, exact for a
/// set-point held over the step. In moving air the vehicle's velocity over the ground is the
/// command plus the air's velocity w(t_k) held over the step (SetAirVelocities):
/// p(k+1) = p(k) + dt (v_ref(k) + w(t_k)), so a steady wind w is the report's bias w.
class KinematicPlant final : public Plant {
 public:
  explicit KinematicPlant(const TeamMatrix& initial_positions_ne_m);

  std::string name() const override { return "kinematic"; }
  int vehicle_count() const override { return static_cast<int>(p_ne_m_.rows()); }
  const TeamMatrix& positions_ne_m() const override { return p_ne_m_; }
  TeamMatrix velocities_ne_mps() const override { return v_ne_mps_; }
  std::optional<PlantFault> Step(const TeamMatrix& v_ref_ne_mps, double dt_s) override;
  void SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) override;

 private:
  TeamMatrix p_ne_m_;
  TeamMatrix v_ne_mps_;  ///< over the ground: v_ref + w
  TeamMatrix air_ne_mps_;  ///< w; empty until set (still air)
};

}  // namespace formsim
