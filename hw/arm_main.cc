// s4c-arm with the simulated arm: the per-arm program's core (hw/arm_program.h) plus the `sim`
// backend (hw/sim_backend.h, MuJoCo) and the `score` subcommand. A hardware build links the
// same core with its own backend and neither MuJoCo nor OSMesa.

#include <s4c/hw/arm_program.h>
#include <s4c/hw/sim_backend.h>

int main(int argc, char** argv) {
  return s4c::hw::ArmMain(argc, argv, {{"sim", s4c::hw::MakeSimBackend}}, s4c::hw::ScoreArmLogsCommand);
}
