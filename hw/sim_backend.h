#pragma once
// The per-arm program's `sim` backend: a MuJoCo world with only this side's arm (the scene
// file's other arm omitted, sim::SceneConfig::omit_arms), paced in real time: each cycle the
// world steps one period, then the deadline clock waits for the next 2 ms deadline, so a step
// that falls behind shows as the clock's lateness and overruns. Around it, what acts on the
// arm: on the leader the operator torques of a free-motion scenario, the weights of a
// hard-contact one (the lockstep trial's, by the same functions, seed and phase included) or
// the door study's operator hand following its plan (mapped through both arms as the lockstep
// door run maps it), started once the side has linked; on the follower its scene (the kitchen
// scale, or the door and its latch).
//
// Scoring: ScoreArmLogs turns the logs of a leader and (optionally) a follower process into a
// lockstep trial's log and scores it with scenarios::Score, so the metrics are the lockstep's.

#include <s4c/hw/arm_program.h>
#include <s4c/scenarios/experiments.h>

#include <string>

namespace s4c::hw {

/// Builds the sim backend (throws ConfigError naming the deployment file's field).
std::unique_ptr<ArmProgramBackend> MakeSimBackend(const ArmProgramContext& context);

/// A trial log (scenarios::MakeTrialLog's channels) from per-arm logs: the leader's rows from
/// the operator's start for the scenario's duration; each matched to the follower's first row
/// that had received the leader's message of that time (without a follower log: the follower
/// as the leader received it, and no follower truth). The leader's last rows whose messages the
/// follower never received before it stopped are left out. Throws ConfigError naming the file.
scenarios::TrialLog ArmLogsToTrial(const scenarios::ExperimentConfig& config, const std::string& leader_dir,
                                   const std::string& follower_dir = "");

/// `s4c-arm score SCENARIO LEADER_DIR [FOLLOWER_DIR]`: prints the metrics, writes
/// LEADER_DIR/metrics.json. Returns the exit code.
int ScoreArmLogsCommand(const std::vector<std::string>& args);

}  // namespace s4c::hw
