#pragma once
// What the simulated plant has that the controller's rigid-body model does not: drive
// friction, reflected rotor inertia, encoder and torque quantization, saturation and noise.
// Loaded from the plant file next to the scene (scenarios/ parses it), never from the URDF.

#include <s4c/controller/common.h>

#include <cmath>
#include <string>

namespace s4c {

/// Per-joint plant parameters of one arm; every vector has one entry per controlled joint.
///
/// Friction torque opposing the joint velocity v:
///   tau_f = F_v v + (F_c + (F_s - F_c) exp(-(v / v_s)^2)) sign(v),
/// realised as MuJoCo dry friction (frictionloss = F_s, a constraint that also holds the joint
/// at rest up to F_s) plus an explicit torque F_v v - (F_s - F_c)(1 - exp(-(v/v_s)^2)) sign(v).
struct ArmPlant {
  JointVector armature;            ///< reflected rotor inertia [kg m^2]
  JointVector viscous;             ///< F_v [N m s/rad]
  JointVector coulomb;             ///< F_c [N m]
  JointVector stiction;            ///< breakaway torque F_s >= F_c [N m]
  double stribeck_velocity = 0.05; ///< v_s [rad/s]
  JointVector offset;              ///< constant torque bias of the drive [N m]
  JointVector encoder_resolution;  ///< joint angle per encoder count [rad]; 0 = exact
  JointVector torque_resolution;   ///< joint torque per command count [N m]; 0 = exact
  JointVector torque_limit;        ///< saturation [N m]; 0 = the URDF effort limit
  JointVector torque_noise;        ///< std of additive Gaussian torque noise per period [N m]
  JointVector hold_damping;        ///< damping applied while holding after a fault [N m s/rad]
  double velocity_cutoff = 180.0;  ///< libbarrett velocity low-pass [rad/s]

  /// A plant with no friction, no armature, no quantization and no noise (the rigid body only).
  static ArmPlant Ideal(int dof);

  /// One arm's block of a plant file (models/scenes/*_plant.yaml); vectors have one entry per
  /// controlled joint.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("armature", &armature);                      // [kg m^2]
    a->Visit("viscous", &viscous);                        // F_v [N m s/rad]
    a->Visit("coulomb", &coulomb);                        // F_c [N m]
    a->Visit("stiction", &stiction);                      // F_s [N m]; default: coulomb
    a->Visit("stribeck_velocity", &stribeck_velocity);    // v_s [rad/s]
    a->Visit("offset", &offset);                          // [N m]
    a->Visit("encoder_resolution", &encoder_resolution);  // [rad]; 0 = exact
    a->Visit("torque_resolution", &torque_resolution);    // [N m]; 0 = exact
    a->Visit("torque_limit", &torque_limit);              // [N m]; 0 = the URDF effort limit
    a->Visit("torque_noise", &torque_noise);              // std [N m]
    a->Visit("hold_damping", &hold_damping);              // [N m s/rad]
    a->Visit("velocity_cutoff", &velocity_cutoff);        // [rad/s]
  }
  /// Throws FieldError (its name prefixed by `where`) if a size differs from dof, a value is
  /// negative or NaN, or stiction < coulomb.
  void Validate(int dof, const std::string& where) const;
};

/// `x` at a resolution of `step` (0: exact): an encoder count, a torque command count.
/// Real-time safe.
inline double Quantize(double x, double step) noexcept { return step > 0 ? step * std::nearbyint(x / step) : x; }

/// The torque limit of each joint's drive: plant.torque_limit where it is set (> 0), else the
/// URDF effort limit `effort` [N m]. Throws ConfigError for a joint with neither. Configure time.
JointVector DriveTorqueLimits(const ArmPlant& plant, const JointVector& effort);

/// What the drives take of a commanded torque `tau`: kBadSize or kNotFinite for a torque of the
/// wrong size or not finite (`cmd` left as it was: the backend then holds); else `cmd` = tau
/// saturated to `limit` and quantized to plant.torque_resolution, and kLimit if it saturated.
/// Shared by every simulated backend (sim::SimArm, FakeArm). Real-time safe.
Status DriveCommand(const ArmPlant& plant, const JointVector& limit, const JointVector& tau, JointVector* cmd) noexcept;

}  // namespace s4c
