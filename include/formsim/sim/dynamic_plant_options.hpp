#pragma once
/// @file
/// The rigid-body plant's physics options that a scenario sets directly (`dynamic.*` keys) and
/// the MuJoCo plant is built with, written once: sim's DynamicParams (the scenario block) and
/// mujoco's DynamicPlantConfig (what the plant is built from) both are a DynamicPlantOptions, so
/// the defaults below are the only ones. Pure: no MuJoCo, no scenario.

#include <optional>

namespace formsim {

/// What the inner loop's horizontal velocity feedback measures (`dynamic.velocity_reference`).
enum class VelocityReference {
  /// The velocity over the ground, v (GPS, motion capture): a wind w is a disturbance the loop
  /// rejects, up to the drag it does not know (docs/air.md).
  kGround,
  /// The velocity through the air, v - w (a vehicle without ground-speed sensing): the loop holds
  /// v - w at its set-point, so a steady wind adds w to the ground velocity, as the report's
  /// bias does.
  kAir,
};

struct DynamicPlantOptions {
  double physics_timestep_s = 0.002;  ///< MuJoCo timestep, s; the outer dt must be a multiple
  double takeoff_altitude_m = 4.0;    ///< altitude set-point of every vehicle, m
  bool vehicle_collisions = false;    ///< vehicle-vehicle contacts

  // Physical causes of the inertia effect, each removable on its own (`formsim compare --ablate`).
  /// The rotors deliver the commanded thrust at once: each physics step sets the motors' state
  /// (the actuators' filter activations) to the command before mj_step (no motor lag).
  bool ideal_motors = false;
  /// The commanded attitude R_WD is reached at once: each physics step sets the body's orientation
  /// to R_WD and its angular velocity to zero, and the rotors give the collective |F| that the
  /// inner loop asks for, evenly.
  bool ideal_attitude = false;
  /// Quadratic aerodynamic drag on the bodies (and its compensation in the inner loop); false
  /// removes both.
  bool aerodynamic_drag = true;
  /// The inner loop's velocity feedback, and the velocity its drag compensation uses: ground
  /// (v, knowing no wind: CDl v |v|) or air (v - w, which is what the drag acts on).
  VelocityReference velocity_reference = VelocityReference::kGround;

  // Air effects, off by default as the report's program flew them (docs/air.md).
  /// Ground effect: each rotor's thrust is its command's times GroundEffectThrustFactor(z, R)
  /// (flight/aero.hpp), z the rotor disc's height above the ground. The inner loop does not know it.
  bool ground_effect = false;
  /// Downwash: a vehicle below another is pushed down by the upper one's wake (DownwashOn(),
  /// flight/aero.hpp). The inner loop does not know it.
  bool downwash = false;
  /// A first-order lag of the actuators, s: each actuator's force follows its control as
  /// da/dt = (u - a) / tau. Empty: an MJCF airframe's (dynamic.airframe: a .xml file) act at once,
  /// as the file's motors do, and a preset keeps the motor_time_constant_s of its file; given, it
  /// replaces that.
  std::optional<double> motor_time_constant_s;
};

}  // namespace formsim
