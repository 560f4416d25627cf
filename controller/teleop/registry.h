#pragma once
// Controllers by name: the six architectures of arm_side.h are registered from the start, and a
// researcher's own bilateral controller joins them under a name of its own, after which every
// scenario, the evaluation and its report run it like the built-in ones. Configure time only
// (allocates, throws, takes a lock).

#include <s4c/controller/run/controller.h>
#include <s4c/controller/teleop/arm_side.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace s4c {

/// What a factory gets to build one arm side.
struct ArmSideContext {
  Role role;                        ///< which side it is
  const RobotModel& model;          ///< the arm's model (outlives the controller)
  const DynamicParameters& params;  ///< its identified parameters (outlive the controller)
  const ArmSideConfig& config;      ///< the scenario's controller settings for this side
  double period;                    ///< control period [s]
};

using ArmSideFactory = std::function<std::unique_ptr<Controller>(const ArmSideContext&)>;

/// Registers a controller under `name`. Throws ConfigError if the name is empty or taken.
void RegisterController(const std::string& name, ArmSideFactory factory);
/// Whether `name` is registered.
bool IsRegisteredController(const std::string& name);
/// Every registered name, the six built-in architectures first.
std::vector<std::string> ControllerNames();
/// Builds the side `context.role` of controller `name`; throws ConfigError listing the names if
/// there is none, or what the factory throws.
std::unique_ptr<Controller> MakeController(const std::string& name, const ArmSideContext& context);

}  // namespace s4c
