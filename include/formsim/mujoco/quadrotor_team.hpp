#pragma once
/// @file
/// The physics of a team of quadrotors in MuJoCo: the compiled scene (scene_xml.hpp), the rotor
/// actuators and quadratic drag. No control here: DynamicPlant closes the loop.

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formsim/flight/airframe.hpp"
#include "formsim/flight/inner_loop.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/mujoco/mjcf_import.hpp"
#include "formsim/model/scene_xml.hpp"
#include "formsim/sim/plant.hpp"

namespace formsim {

/// Holds mjModel (immutable after compilation, possibly shared with other teams of the same
/// model) and owns mjData (the state) of one team, or of one shard of a large team. Vehicle
/// indices i of the accessors count the vehicles of this model (0 .. vehicle_count() - 1); faults
/// name and index the large team's vehicle first_vehicle_index() + i.
///
/// Step(): the quadratic drag of the airframe (airframe.hpp), a force and a moment at the centre of
/// mass, on the velocity through the air v_W - w_W (w_W: the air's velocity at the vehicle,
/// SetAirVelocity(); zero in still air),
///   F_W = -CDl (v_W - w_W) |v_W - w_W| (per world axis),  M_B = -CDr w_B |w_B| (per body axis),
/// is written to the free joint's qfrc_applied (whose dofs take F_W and M_B as they are), and then
/// mj_step advances one timestep (Euler). The rotor thrust
/// commands set with SetRotorCommands() hold until changed.
class QuadrotorTeam {
 public:
  /// Compiles the scene of @p options.
  /// @param first_vehicle_index the large team's index (0-based) of this model's vehicle 0.
  /// @throws std::invalid_argument for bad options or a mocap scene; std::runtime_error if MuJoCo
  ///         rejects the model.
  QuadrotorTeam(const Airframe& airframe, const SceneOptions& options, int first_vehicle_index = 0);

  /// A team of an MJCF airframe's vehicle: the scene of BuildMjcfSceneXml(*mjcf, options,
  /// motor_time_constant_s); @p airframe is mjcf->Summary() (its drag, none, is what Step()
  /// applies). Its controls are set with SetControls(), one per actuator of the vehicle.
  QuadrotorTeam(const Airframe& airframe, std::shared_ptr<const MjcfAirframe> mjcf,
                const SceneOptions& options, std::optional<double> motor_time_constant_s,
                int first_vehicle_index = 0);

  /// A team of @p prototype's model (shared, not compiled again) whose vehicle i starts at
  /// initial_positions_ne_m.row(i) instead, at the model's initial altitude and attitude, at rest.
  /// A free body's pose is its joint's qpos alone (MuJoCo ignores the body's position in the
  /// model), so this team moves as one compiled at these positions would.
  /// @throws std::invalid_argument unless there is one finite row per vehicle of the prototype.
  QuadrotorTeam(const QuadrotorTeam& prototype, const TeamMatrix& initial_positions_ne_m,
                int first_vehicle_index);

  int vehicle_count() const { return static_cast<int>(vehicles_.size()); }
  /// The large team's index (0-based) of this model's vehicle 0.
  int first_vehicle_index() const { return first_vehicle_index_; }
  const Airframe& airframe() const { return airframe_; }
  const std::string& xml() const { return *xml_; }
  const mjModel& model() const { return *model_; }
  mjData& data() { return *data_; }
  const mjData& data() const { return *data_; }
  double time_s() const { return data_->time; }
  double timestep_s() const { return model_->opt.timestep; }
  double gravity_mps2() const { return -model_->opt.gravity[2]; }

  /// Vehicle i's state (from qpos/qvel, so valid right after a step).
  VehicleState state(int i) const;
  /// Rotor thrust commands (the actuators' controls), N; MuJoCo clamps them to [f_min, f_max].
  void SetRotorCommands(int i, const Eigen::Vector4d& thrusts_n);
  /// Sets the motors' present thrust (the filter activations) and commands, e.g. to start hovering.
  void SetRotorThrusts(int i, const Eigen::Vector4d& thrusts_n);
  /// Vehicle i's actuator controls (an MJCF airframe's, in the order of MjVehicle::actuator_ids);
  /// MuJoCo clamps them to their ctrlrange.
  void SetControls(int i, const Eigen::VectorXd& u);
  /// Sets the actuators' present state (their activations, if they have a lag) and controls.
  void SetControlStates(int i, const Eigen::VectorXd& u);
  /// The MJCF airframe, or null for a built-in one.
  const std::shared_ptr<const MjcfAirframe>& mjcf() const { return mjcf_; }
  /// Sets vehicle i's orientation (body axes in W) and zeroes its angular velocity; its position
  /// and linear velocity are kept.
  void SetAttitude(int i, const Eigen::Matrix3d& R_WB);
  /// The motors' present thrust (activations), N.
  Eigen::Vector4d rotor_thrusts_n(int i) const;
  /// The air's velocity at vehicle i in W (m/s), which its drag acts against; held until set
  /// again, zero until then.
  void SetAirVelocity(int i, const Eigen::Vector3d& air_W_mps) {
    air_W_mps_[static_cast<size_t>(i)] = air_W_mps;
  }
  const Eigen::Vector3d& air_velocity_W_mps(int i) const {
    return air_W_mps_[static_cast<size_t>(i)];
  }

  /// Drag of every vehicle (ApplyDrag with its present state), then one mj_step.
  void Step();
  /// Writes vehicle i's quadratic drag for state @p s (which must be its present state) into
  /// qfrc_applied; StepPhysics() then applies it. For callers that already hold the state.
  void ApplyDrag(int i, const VehicleState& s);
  /// The same for vehicle i's present state, read from qvel alone.
  void ApplyDrag(int i);
  /// Clears vehicle i's applied generalised forces (no drag).
  void ClearAppliedForces(int i);

  // Air effects (flight/aero.hpp): added to qfrc_applied after ApplyDrag or ClearAppliedForces.
  /// Vehicle i's rotor disc centres (its actuators' sites) in W for state @p s, m, in rotor order.
  std::array<Eigen::Vector3d, 4> rotor_discs_W_m(int i, const VehicleState& s) const;
  /// GroundEffectThrustFactor(z_k, R) of each rotor k of vehicle i in state @p s: z_k the height
  /// of its disc above the ground plane (z = 0), R the airframe's rotor radius.
  Eigen::Vector4d ground_effect_factors(int i, const VehicleState& s) const;
  /// Adds the ground effect's extra thrust of vehicle i (in state @p s, its present one) to
  /// qfrc_applied: rotor k, at r_k in B with present thrust f_k (its activation) along its
  /// actuator's axis a_k (B), gives dF_B = (factor_k - 1) f_k a_k more, so that it delivers
  /// factor_k f_k in all: F_W += R_WB dF_B at the centre of mass and M_B += r_k x dF_B. Its yaw
  /// reaction torque is unchanged (the factor compares thrusts at the same power).
  void AddGroundEffect(int i, const VehicleState& s);
  /// Adds the world force @p F_W (N) at vehicle i's centre of mass to qfrc_applied.
  void AddForce(int i, const Eigen::Vector3d& F_W);
  /// Moves vehicle i, at rest, to height @p z_m (its centre of mass), keeping x, y and attitude;
  /// for a start in the air before the first step.
  void SetAltitude(int i, double z_m);
  /// Sets vehicle i's linear velocity (W, m/s), keeping its pose and angular velocity; for a start
  /// in the air before the first step.
  void SetVelocity(int i, const Eigen::Vector3d& v_W_mps);
  /// One mj_step with the drag and commands as they are.
  void StepPhysics() { mj_step(model_.get(), data_.get()); }

  /// Checks the state after a step: a vehicle upside down (tilt > 90 deg), non-finite state, a
  /// vehicle with airborne[i] touching the ground, or a new MuJoCo warning. Returns the first
  /// problem found; its vehicle (index and number in the message) is first_vehicle_index() + i.
  std::optional<PlantFault> CheckHealth(const std::vector<bool>& airborne) const;

  /// Appends the pairs of vehicles (the large team's indices, first < second) that MuJoCo's
  /// d->contact lists as touching: a contact between geoms of two different vehicles' bodies, as
  /// found by the collision pass of the last mj_step (the state one physics step before the
  /// present one). A pair with several contacts is appended once; the order is the contacts'.
  void AppendVehicleContacts(std::vector<std::pair<int, int>>& pairs) const;

 private:
  struct Vehicle {
    int body = -1;
    int qpos = -1;  ///< address of the free joint's 7 qpos
    int qvel = -1;  ///< address of its 6 qvel
    std::vector<int> actuators;  ///< four rotors, or an MJCF airframe's actuators
  };

  /// Runs mj_forward and records the warning counters (the baseline of CheckHealth()).
  void Settle();

  /// Finds the bodies, joints, actuators and geoms of the compiled scene of @p n vehicles.
  void Index(int n);

  Airframe airframe_;
  std::shared_ptr<const MjcfAirframe> mjcf_;
  int first_vehicle_index_ = 0;
  std::shared_ptr<const std::string> xml_;
  std::shared_ptr<const mjModel> model_;
  MjDataPtr data_;
  std::vector<Vehicle> vehicles_;
  std::vector<Eigen::Vector3d> air_W_mps_;  ///< per vehicle, the air's velocity in W
  std::vector<int> vehicle_of_geom_;  ///< -1 for geoms of no vehicle
  int ground_geom_ = -1;
  std::array<int, mjNWARNING> warnings_at_start_{};
};

}  // namespace formsim
