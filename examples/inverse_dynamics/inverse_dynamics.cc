// inverse_dynamics: loads an arm file (default: the installed leader, models/wam/leader.yaml)
// and prints, per controlled joint, the gravity torque g(q) that holds the arm at q (default:
// the arm file's home pose) and the inverse-dynamics torque tau(q, 0, ddq) of a unit
// acceleration of every joint.
//   inverse_dynamics [ARM_FILE [q1 q2 ...]]

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/model/robot_model.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : std::string(S4C_DATA_DIR) + "/models/wam/leader.yaml";
    const s4c::ArmFile arm = s4c::LoadArmFile(path);
    const s4c::RobotModel model = s4c::RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
    const int n = model.dof();
    s4c::JointVector q = arm.home;
    if (argc > 2) {
      if (argc - 2 != n) {
        std::fprintf(stderr, "inverse_dynamics: expected %d joint positions, found %d\n", n, argc - 2);
        return 2;
      }
      for (int k = 0; k < n; ++k) {
        char* end = nullptr;
        q(k) = std::strtod(argv[2 + k], &end);
        if (end == argv[2 + k] || *end != '\0') {
          std::fprintf(stderr, "inverse_dynamics: q%d: expected a number [rad], found '%s'\n", k + 1, argv[2 + k]);
          return 2;
        }
      }
    }
    s4c::DynamicsWorkspace ws(model);  // every buffer the real-time functions need
    s4c::JointVector g, tau;
    const s4c::JointVector zero = s4c::JointVector::Zero(n), ones = s4c::JointVector::Ones(n);
    if (s4c::GravityTorque(model, ws, q, &g) != s4c::Status::kOk ||
        s4c::InverseDynamics(model, ws, q, zero, ones, &tau) != s4c::Status::kOk) {
      std::fprintf(stderr, "inverse_dynamics: non-finite result\n");
      return 1;
    }
    std::printf("%s (%s), %d joints\n", model.name().c_str(), arm.path.c_str(), n);
    std::printf("  %-12s %10s %14s %22s\n", "joint", "q [rad]", "g(q) [N m]", "tau(q,0,1) [N m]");
    for (int k = 0; k < n; ++k)
      std::printf("  %-12s %10.4f %14.5f %22.5f\n", model.joints()[k].name.c_str(), q(k), g(k), tau(k));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inverse_dynamics: %s\n", e.what());
    return 1;
  }
}
