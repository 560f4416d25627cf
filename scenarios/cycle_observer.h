#pragma once
// A watcher of a lockstep run, called once per 2 ms cycle by RunTrial (experiments.h) and
// RunDoorTrial (door_study.h) after the cycle's log row: the live viewer (`s4c view`) paces the
// run against the wall clock, draws it and handles its window's input from here, so what it
// shows is the headless run itself, not a copy of its loop. Absent (nullptr, the default) the
// runs are exactly the headless ones.

#include <s4c/controller/common.h>
#include <s4c/sim/door_hand.h>

#include <cstdint>
#include <limits>

namespace s4c::sim {
class World;
}

namespace s4c::scenarios {

/// What a run knows about the cycle it just ran, beyond the world's state.
struct CycleInfo {
  std::uint64_t cycle = 0;   ///< index of the cycle just run (0 = the first)
  std::uint64_t cycles = 0;  ///< cycles the run has in all
  double t = 0;              ///< simulated time at the start of the cycle [s]
  /// Door: the waypoint being approached or held (its name in the scenario file); else null.
  const char* phase = nullptr;
  /// Door: where the operator's hand pulls the leader's tool this cycle (world frame); else null.
  const sim::HandTarget* hand_target = nullptr;
  /// Free motion: the operator's torque applied on the leader's joints this cycle [N m]; else null.
  const JointVector* operator_torque = nullptr;
  /// Hard contact: the mass hung on the leader's tool this cycle (it is hung on over the
  /// scenario's load_time) [kg]; NaN otherwise.
  double weight_kg = std::numeric_limits<double>::quiet_NaN();
};

/// Called by the run loops of RunTrial and RunDoorTrial after every cycle, on the run's thread.
/// Not real-time safe by contract: an observer may block (the viewer does while paused).
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  /// After cycle `info.cycle`; `world` holds the state it ended in. Returns false to end the run
  /// there (the run returns its log up to this cycle, as a stopped run would).
  virtual bool AfterCycle(const sim::World& world, const CycleInfo& info) = 0;
};

}  // namespace s4c::scenarios
