// The per-arm program's core with no backend of its own: what a hardware build of s4c-arm
// links before its backend. Package.ArmProgramCoreLinksNoSimulator checks that it needs neither
// MuJoCo nor OSMesa; run, it names the backends it lacks.

#include <s4c/hw/arm_program.h>

int main(int argc, char** argv) { return s4c::hw::ArmMain(argc, argv, {}); }
