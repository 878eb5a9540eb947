#pragma once
/// @file
/// The interface every plant (kinematic, lagged, MuJoCo quadrotors) offers the outer layer.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "formsim/core/types.hpp"

namespace formsim {

/// What a plant reports after a step: nothing (healthy) or why it can no longer be trusted.
struct PlantFault {
  std::string message;          ///< e.g. "vehicle 2 flipped (tilt 95 deg)"
  std::optional<int> vehicle;   ///< 0-based vehicle index, when one vehicle is to blame
};

/// A vehicle's full pose, for drawing: position and attitude in the MuJoCo world W, which is ENU
/// (x East, y North, z Up; see model/frames.hpp), body frame FLU.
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

  /// Rotor-tip to rotor-tip diameter of the airframe (m), for plants that have one: closer than
  /// this, two vehicles would touch.
  virtual std::optional<double> airframe_span_m() const { return std::nullopt; }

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

}  // namespace formsim
