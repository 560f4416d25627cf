#pragma once
// Shards of a multi-trial command (`--shard K/N`, scenarios/jobs.h) and their merge (`s4c
// merge`). A shard's folder holds the files its jobs wrote (trial CSVs, end frames) and
// shard.json: the manifest (command, the options that determine the job list, a hash of the
// resolved configuration, K, N, the job count, the shard's job names) and every job's result,
// exactly (doubles as JSON's shortest round-trip text, non-finite values as "nan", "inf",
// "-inf"). The merge checks that the shards are the N distinct shards of one configuration and
// hands the results, in job order, to the command's own report stage. Configure-time code.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/jobs.h>

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace s4c::scenarios {

/// The commands `s4c merge` combines (and that accept --shard).
inline const std::vector<std::string> kShardedCommands{"evaluate", "sweep", "door-sweep", "delay-sweep"};

/// A double as shard.json keeps it, and back: exact, non-finite values as strings.
nlohmann::json ExactNumber(double v);
double ExactDouble(const nlohmann::json& j, const std::string& where);

/// Every field of a TrialMetrics, and back (throws ConfigError naming `where` and the field).
nlohmann::json TrialMetricsJson(const TrialMetrics& m);
TrialMetrics TrialMetricsFromJson(const nlohmann::json& j, const std::string& where);
/// Every field of a door-sweep cell, and back.
nlohmann::json DoorSweepCellJson(const DoorSweepCell& c);
DoorSweepCell DoorSweepCellFromJson(const nlohmann::json& j, const std::string& where);

/// 16 hex digits (FNV-1a, 64 bit) of `configuration.dump()`: equal configurations, equal hashes.
std::string ConfigurationHash(const nlohmann::json& configuration);
/// 16 hex digits of a file's bytes ("" if it cannot be read): a scenario file edited between
/// the shards changes the configuration.
std::string FileHash(const std::string& path);

/// One shard's shard.json.
struct ShardManifest {
  std::string dir;      ///< the folder it was read from
  std::string command;  ///< evaluate, sweep, door-sweep
  nlohmann::json options;  ///< the command's options as given (what the job list depends on)
  std::string hash;     ///< ConfigurationHash of the resolved configuration
  Shard shard;
  int job_count = 0;    ///< of the whole run
  std::vector<int> jobs;  ///< the shard's job indices
  std::vector<std::string> job_names;
  std::vector<nlohmann::json> results;  ///< per job of `jobs`
  double wall_seconds = 0;
};

/// Writes `<dir>/shard.json`.
void WriteShardManifest(const std::string& dir, const ShardManifest& manifest);
/// Reads the shard.json of every folder and checks that they are the shards 1..N of one
/// command and configuration, each once, each complete. Throws ConfigError naming the folder:
/// no shard.json, a different command, configuration (hash) or N, a shard missing or given
/// twice. Returns them in shard order.
std::vector<ShardManifest> ReadShards(const std::vector<std::string>& dirs);
/// The results of all shards by job index (0..job_count-1, each exactly once).
std::vector<nlohmann::json> MergedResults(const std::vector<ShardManifest>& shards);
/// Copies every file below each shard's `subfolder` (e.g. "trials") into `out`/`subfolder`.
void CopyShardFiles(const std::vector<ShardManifest>& shards, const std::string& subfolder, const std::string& out);

}  // namespace s4c::scenarios
