#pragma once
// The chain an arm file names (base and tip link, controlled and locked joints), checked against
// the URDF before a RobotModel is built from it. Configure time only.

#include <s4c/controller/model/robot_model.h>

#include <string>

namespace s4c {

/// Checks the names `spec` gives against a parsed URDF, before RobotModel::FromUrdf builds the
/// chain, and throws FieldError at the field that holds the mistake (so that a file loader names
/// its own file and line, not only the URDF): a base or tip link the URDF lacks, a tip not below
/// the base, a controlled joint the URDF lacks, off the path or listed twice, a locked joint the
/// URDF lacks or locked outside its limits. `source` names the URDF in the message.
void CheckChainNames(const urdf::ModelInterface& urdf, const ChainSpec& spec, const std::string& source);

}  // namespace s4c
