// s4c-arm-barrett: the per-arm program's core (hw/arm_program.h) with the `barrett` backend
// (hw/barrett/arm_barrett.h): one side of the teleoperator on a real WAM. Links libbarrett,
// neither MuJoCo nor OSMesa; built with -DS4C_WITH_LIBBARRETT=ON only (docs/libbarrett.md).

#include <s4c/hw/arm_program.h>
#include <s4c/hw/barrett/arm_barrett.h>

int main(int argc, char** argv) { return s4c::hw::ArmMain(argc, argv, {{"barrett", s4c::hw::MakeBarrettBackend}}); }
