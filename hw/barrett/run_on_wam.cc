#include <s4c/hw/barrett/run_on_wam.h>

#include <cmath>

namespace s4c::hw {

WamSessionConfig SessionConfigFor(const BarrettArmConfig& config) {
  WamSessionConfig s = config.session;
  const int n = s.adapter.controlled;
  config.limits.Validate(n);
  for (int j = 0; j < n; ++j) s.adapter.torque_limit[j] = std::abs(config.limits.torque_limit(j));
  const SafetyBoardLimits board = SafetyBoardLimitsFor(config.limits, s.adapter.dof);
  s.torque_fault = board.torque_fault;
  s.velocity_fault = board.velocity_fault;
  return s;
}

WamRunReport RunOnWam(const BarrettArmConfig& config, const LoopFactory& factory, const std::atomic<bool>& stop) {
  WamSession session(SessionConfigFor(config));
  WamBackend backend(&session.cycle());
  ExternalClock clock(&session.cycle());
  std::unique_ptr<WamProgram> program = factory(backend, clock);
  if (!program) throw ConfigError("RunOnWam: the loop factory returned no program");
  RunLoopCallback callback(&program->loop(), program->hooks());
  session.Connect(&callback);
  WamRunReport report;
  report.event = session.Monitor(stop);
  session.Stop(config.session.wait_for_shift_activate && report.event == WamEvent::kStopRequested);
  report.worst = callback.worst();
  report.cycles = program->loop().cycle();
  report.hold_reasons = session.cycle().hold_reasons.load();
  report.first_fault = program->loop().DescribeFirstFault();
  return report;
}

}  // namespace s4c::hw
