#pragma once
/// @file
/// The report's vehicle model: velocity equals the biased command (eq. 1, assumption 2.1).

#include "formsim/sim/plant.hpp"

namespace formsim {

/// p(k+1) = p(k) + dt v_ref(k), with v_ref = u_sent + b: explicit Euler of eq. 1, exact for a
/// set-point held over the step.
class KinematicPlant final : public Plant {
 public:
  explicit KinematicPlant(const TeamMatrix& initial_positions_ne_m);

  std::string name() const override { return "kinematic"; }
  int vehicle_count() const override { return static_cast<int>(p_ne_m_.rows()); }
  const TeamMatrix& positions_ne_m() const override { return p_ne_m_; }
  TeamMatrix velocities_ne_mps() const override { return v_ne_mps_; }
  std::optional<PlantFault> Step(const TeamMatrix& v_ref_ne_mps, double dt_s) override;

 private:
  TeamMatrix p_ne_m_;
  TeamMatrix v_ne_mps_;
};

}  // namespace formsim
