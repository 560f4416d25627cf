#pragma once
// The door of the case study: a panel on a hinge and a lever handle on its own hinge (both
// MuJoCo joints with their springs and dampers, models/scenes/door.xml), and the latch that
// couples them. The latch is the one part MuJoCo's joints cannot express: while the bolt is
// out, the door hinge's upper limit sits at the bolt's play, so the frame holds the door shut
// through the joint-limit constraint. The bolt retracts when the handle is pressed past the
// release angle and catches again once the door is back within the play and the handle is
// released.

#include <s4c/sim/world.h>

#include <string>

namespace s4c::sim {

struct DoorConfig {
  std::string hinge_joint = "door_hinge";
  std::string handle_joint = "door_handle";
  double release_angle = 0.45;  ///< handle angle that retracts the bolt [rad]
  double play = 0.005;          ///< door travel the engaged bolt allows [rad]

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("hinge_joint", &hinge_joint);      // MJCF joint of the panel
    a->Visit("handle_joint", &handle_joint);    // MJCF joint of the lever handle
    a->Visit("release_angle", &release_angle);  // [rad] of handle travel
    a->Visit("play", &play);                    // [rad]
  }
  /// Throws FieldError on a non-positive angle.
  void Validate() const;
};

class Door {
 public:
  /// Finds the joints in `world`'s scene; throws ConfigError naming the missing joint. The
  /// door starts latched.
  Door(World& world, const DoorConfig& config);

  /// Once per control period, before World::Step: updates the latch from the handle and door
  /// angles and sets the hinge limit. Real-time safe.
  void Update() noexcept;

  double angle() const noexcept;         ///< door opening angle [rad], 0 = shut
  double handle_angle() const noexcept;  ///< handle travel [rad], 0 = at rest
  bool latched() const noexcept { return latched_; }
  const DoorConfig& config() const noexcept { return config_; }
  /// The door as the scene builds it, for reports: panel size and mass, the closer's torque at
  /// the stop, its rate and damping, the handle's spring and travel, the release angle.
  std::string Describe() const;

 private:
  World& world_;
  DoorConfig config_;
  int hinge_ = -1, handle_ = -1;
  int hinge_qpos_ = -1, handle_qpos_ = -1;
  double open_limit_ = 0;  // the hinge's upper limit of the scene, when unlatched
  bool latched_ = true;
};

}  // namespace s4c::sim
