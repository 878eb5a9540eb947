#pragma once
/// @file
/// The interface every plant (kinematic, lagged, MuJoCo quadrotors) offers the outer layer.

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "formsim/core/types.hpp"

namespace formsim {

/// Where a run's state stops being physical (docs/reliability.md, "Divergence and saturation").
/// A bound is on a vehicle's Euclidean norm of the two horizontal components; a value that is
/// not finite is beyond every bound.
struct HealthBounds {
  static constexpr double kPosition_m = 1e6;        ///< |p_i|, true position
  static constexpr double kSpeed_mps = 1e3;         ///< |v_ref_i| (the actuator's input), |v_i|
  static constexpr double kBiasEstimate_mps = 1e3;  ///< |b_hat_i|
  /// The trace of a vehicle's filter covariance P (its variances summed, m^2 and (m/s)^2). P
  /// evolves without the data, so an off-diagonal entry turns non-finite only with a variance in
  /// the next prediction.
  static constexpr double kCovariance = 1e12;
  /// |v_ref_i| above this saturates the vehicle on every plant (the largest bias a scenario may
  /// give is 50 m/s); the dynamic plant also saturates at its tilt or rotor limits.
  static constexpr double kSaturationSpeed_mps = 50.0;
  /// A vehicle saturated without a break for longer than this ends the run as diverged.
  static constexpr double kMaxSaturatedTime_s = 10.0;
};

/// What a plant reports after a step: nothing (healthy) or why it can no longer be trusted.
struct PlantFault {
  std::string message;          ///< e.g. "vehicle 2 flipped (tilt 95 deg)"
  std::optional<int> vehicle;   ///< 0-based vehicle index, when one vehicle is to blame
  std::string quantity = "plant state";  ///< what broke: "position", "velocity", "tilt", ...
  double value = std::numeric_limits<double>::quiet_NaN();  ///< its value, when it has one
  double bound = std::numeric_limits<double>::quiet_NaN();  ///< the bound it broke, if any
};

/// A vehicle's full pose, for drawing: position and attitude in the MuJoCo world W, which is ENU
/// (x East, y North, z Up; see model/frames.hpp), body frame FLU.
/// The vehicle a rigid-body plant flies, as summary.json's `airframe` block reports it.
struct AirframeInfo {
  std::string name;    ///< the preset's name, or the MJCF file's model name
  std::string source;  ///< models/airframes/<name>.yaml, or the MJCF file's absolute path
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_diag_kg_m2 = Eigen::Vector3d::Zero();  ///< about the centre of mass
  std::string actuation;  ///< "per_rotor" or "wrench"
  int rotor_count = 0;    ///< 0 for a wrench
  double span_m = 0.0;    ///< as airframe_span_m()
  /// An MJCF file's rewrites on its way into the team scene (mujoco/mjcf_import.hpp); empty for
  /// a preset.
  std::vector<std::string> rewrites;
};

struct VehiclePose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

/// A team of vehicles that track horizontal velocity set-points.
///
/// The outer layer calls Step() once per scenario step with the biased set-point each vehicle's
/// actuator really receives, v_ref = u_sent + b (report eq. 1); how closely the vehicles follow it
/// is the plant's physics. Positions are true positions; sensing is the outer layer's business.
class Plant {
 public:
  virtual ~Plant() = default;

  /// Short name used in outputs: "kinematic", "lagged", "dynamic".
  virtual std::string name() const = 0;
  virtual int vehicle_count() const = 0;

  /// True horizontal positions now (N x 2, m).
  virtual const TeamMatrix& positions_ne_m() const = 0;
  /// True horizontal velocities now (N x 2, m/s).
  virtual TeamMatrix velocities_ne_mps() const = 0;

  /// Advances the plant by dt_s holding v_ref (N x 2, m/s); returns a fault if the physics broke.
  virtual std::optional<PlantFault> Step(const TeamMatrix& v_ref_ne_mps, double dt_s) = 0;

  /// The air's horizontal velocity at each vehicle (N x 2, m/s; where the air goes), held over
  /// the following Step() calls until set again; still air (zero) until it is first set. How the
  /// air moves a vehicle is the plant's physics (docs/air.md). The simulation calls it only for a
  /// scenario with a wind block. A plant without a model of the air refuses it:
  /// @throws std::logic_error by default.
  virtual void SetAirVelocities(const TeamMatrix& air_velocity_ne_mps);

  /// Whether vehicle @p vehicle was held back by its own limits during the last Step() (the
  /// dynamic plant: its inner loop at the tilt limit or its rotors at their thrust limits). The
  /// planar plants have none: false.
  virtual bool saturated(int /*vehicle*/) const { return false; }
  /// Whether saturated(i) holds for some vehicle (one call a step, where most steps have none).
  virtual bool any_saturated() const { return false; }

  /// Rotor-tip to rotor-tip diameter of the airframe (m), for plants that have one: closer than
  /// this, two vehicles would touch.
  virtual std::optional<double> airframe_span_m() const { return std::nullopt; }
  /// The airframe of a rigid-body plant; nullopt for the planar plants.
  virtual std::optional<AirframeInfo> airframe_info() const { return std::nullopt; }

  /// For plants with their own vehicle-to-vehicle contact model (the dynamic plant with
  /// dynamic.vehicle_collisions): the pairs of vehicles (0-based, first < second, sorted, each
  /// once) whose bodies touch now. nullopt for plants where vehicles cannot touch.
  virtual std::optional<std::vector<std::pair<int, int>>> vehicle_contacts() const {
    return std::nullopt;
  }

  /// Poses of all vehicles now, for plants that have attitude and altitude; empty for planar
  /// plants (a renderer then draws them level at a nominal altitude).
  virtual std::optional<std::vector<VehiclePose>> poses_W() const { return std::nullopt; }

  /// Names of the plant's own timeseries columns (after the common ones); empty by default.
  virtual std::vector<std::string> ExtraColumnNames() const { return {}; }
  /// Appends the current values of ExtraColumnNames(), in the same order.
  virtual void AppendExtraColumns(std::vector<double>& /*row*/) const {}
};

inline void Plant::SetAirVelocities(const TeamMatrix& /*air_velocity_ne_mps*/) {
  throw std::logic_error("the " + name() + " plant has no model of the air");
}

}  // namespace formsim
