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
  v_ne_mps_ = v_ref_ne_mps;
  p_ne_m_ += dt_s * v_ref_ne_mps;
  if (!p_ne_m_.allFinite()) return PlantFault{"non-finite position", std::nullopt};
  return std::nullopt;
}

}  // namespace formsim
