#include "formsim/plants/kinematic_plant.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

KinematicPlant::KinematicPlant(const TeamMatrix& initial_positions_ne_m)
    : p_ne_m_(initial_positions_ne_m),
      v_ne_mps_(TeamMatrix::Zero(initial_positions_ne_m.rows(), 2)) {}

std::optional<PlantFault> KinematicPlant::Step(const TeamMatrix& v_ref_ne_mps, double dt_s) {
  // v = v_ref and p += dt v, coefficient by coefficient as Eigen forms it, with the finiteness
  // check in the same pass (x - x is 0 for a finite x, NaN for inf and NaN, and NaN != 0): one
  // loop over 2N numbers instead of Eigen's dynamic-size expressions and a second pass, which
  // cost a small team's step more than the arithmetic.
  if (v_ref_ne_mps.rows() != p_ne_m_.rows()) {
    throw std::invalid_argument("KinematicPlant::Step: the command must be N x 2");
  }
  const Eigen::Index size = p_ne_m_.size();
  double* p = p_ne_m_.data();
  double* v_now = v_ne_mps_.data();
  const double* v = v_ref_ne_mps.data();
  double finite = 0.0;
  if (air_ne_mps_.size() == 0) {
    for (Eigen::Index k = 0; k < size; ++k) {
      v_now[k] = v[k];
      p[k] += dt_s * v[k];
      finite += p[k] - p[k];
    }
  } else {
    // The air carries the vehicle: its ground velocity is v_ref + w.
    const double* w = air_ne_mps_.data();
    for (Eigen::Index k = 0; k < size; ++k) {
      v_now[k] = v[k] + w[k];
      p[k] += dt_s * v_now[k];
      finite += p[k] - p[k];
    }
  }
  if (finite != 0.0) return PlantFault{"non-finite position", std::nullopt, "position"};
  return std::nullopt;
}

void KinematicPlant::SetAirVelocities(const TeamMatrix& air_velocity_ne_mps) {
  if (air_velocity_ne_mps.rows() != p_ne_m_.rows() || air_velocity_ne_mps.cols() != 2) {
    throw std::invalid_argument("KinematicPlant::SetAirVelocities: the air velocity must be N x 2");
  }
  air_ne_mps_ = air_velocity_ne_mps;
}

}  // namespace formsim
