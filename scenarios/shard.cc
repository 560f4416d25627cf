#include <s4c/scenarios/shard.h>

#include <s4c/controller/common.h>
#include <s4c/controller/io/atomic_file.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

json ExactNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double ExactDouble(const json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw ConfigError(where + ": expected a number, \"nan\", \"inf\" or \"-inf\", found " + j.dump());
}

namespace {

json ExactArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(ExactNumber(v(i)));
  return a;
}

// A field of a shard's result: present, of the kind expected.
const json& Field(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw ConfigError(where + ": no field '" + key + "'");
  return j[key];
}

template <class Vector>
Vector ExactVector(const json& j, const std::string& key, const std::string& where) {
  const json& a = Field(j, key, where);
  if (!a.is_array()) throw ConfigError(where + "." + key + ": expected an array, found " + a.dump());
  if (a.size() > static_cast<size_t>(kMaxDof) && std::is_same<Vector, JointVector>::value)
    throw ConfigError(where + "." + key + ": expected at most " + std::to_string(kMaxDof) + " values, found " +
                      std::to_string(a.size()));
  Vector v(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) v(static_cast<Eigen::Index>(i)) = ExactDouble(a[i], where + "." + key);
  return v;
}

double Number(const json& j, const std::string& key, const std::string& where) {
  return ExactDouble(Field(j, key, where), where + "." + key);
}

int Integer(const json& j, const std::string& key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_number_integer()) throw ConfigError(where + "." + key + ": expected an integer, found " + v.dump());
  return v.get<int>();
}

std::string Text(const json& j, const std::string& key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_string()) throw ConfigError(where + "." + key + ": expected a string, found " + v.dump());
  return v.get<std::string>();
}

bool Flag(const json& j, const std::string& key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_boolean()) throw ConfigError(where + "." + key + ": expected true or false, found " + v.dump());
  return v.get<bool>();
}

// The joint-vector fields of TrialMetrics, one list for both directions.
struct VectorField {
  const char* key;
  JointVector TrialMetrics::*field;
};
const std::vector<VectorField>& VectorFields() {
  static const std::vector<VectorField> fields = {
      {"tracking_nrmse", &TrialMetrics::tracking_nrmse},
      {"leader_impedance", &TrialMetrics::leader_impedance},
      {"force_tracking_nrmse", &TrialMetrics::force_tracking_nrmse},
      {"z11", &TrialMetrics::z11},
      {"estimation_nrmse_leader", &TrialMetrics::estimation_nrmse_leader},
      {"estimation_nrmse_follower", &TrialMetrics::estimation_nrmse_follower},
      {"group_tracking_nrmse", &TrialMetrics::group_tracking_nrmse},
      {"group_leader_impedance", &TrialMetrics::group_leader_impedance},
      {"group_force_tracking_nrmse", &TrialMetrics::group_force_tracking_nrmse},
      {"group_z11", &TrialMetrics::group_z11},
      {"group_estimation_nrmse_leader", &TrialMetrics::group_estimation_nrmse_leader},
      {"group_estimation_nrmse_follower", &TrialMetrics::group_estimation_nrmse_follower}};
  return fields;
}

struct ScalarField {
  const char* key;
  double TrialMetrics::*field;
};
const std::vector<ScalarField>& ScalarFields() {
  static const std::vector<ScalarField> fields = {{"scale_mean_newton", &TrialMetrics::scale_mean_newton},
                                                  {"scale_start_newton", &TrialMetrics::scale_start_newton},
                                                  {"scale_end_newton", &TrialMetrics::scale_end_newton},
                                                  {"min_energy", &TrialMetrics::min_energy},
                                                  {"channel_min_energy", &TrialMetrics::channel_min_energy},
                                                  {"max_position_error", &TrialMetrics::max_position_error}};
  return fields;
}

std::string Hex(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

json TrialMetricsJson(const TrialMetrics& m) {
  json j = {{"controller", m.controller}, {"magnitude", m.magnitude}, {"trial", m.trial}, {"faults", m.faults},
            {"fault_description", m.fault_description}};
  for (const VectorField& f : VectorFields()) j[f.key] = ExactArray(m.*f.field);
  for (const ScalarField& f : ScalarFields()) j[f.key] = ExactNumber(m.*f.field);
  for (int side = 0; side < 2; ++side) {
    j["observed_min"].push_back(ExactNumber(m.observed_min[side]));
    j["dissipated"].push_back(ExactNumber(m.dissipated[side]));
    j["damping_fraction"].push_back(ExactNumber(m.damping_fraction[side]));
    j["saturation"].push_back({{"fraction", ExactArray(m.saturation[side].fraction)},
                               {"seconds", ExactArray(m.saturation[side].seconds)}});
  }
  return j;
}

TrialMetrics TrialMetricsFromJson(const json& j, const std::string& where) {
  TrialMetrics m;
  m.controller = Text(j, "controller", where);
  m.magnitude = Integer(j, "magnitude", where);
  m.trial = Integer(j, "trial", where);
  m.faults = Integer(j, "faults", where);
  m.fault_description = Text(j, "fault_description", where);
  for (const VectorField& f : VectorFields()) m.*f.field = ExactVector<JointVector>(j, f.key, where);
  for (const ScalarField& f : ScalarFields()) m.*f.field = Number(j, f.key, where);
  for (const char* key : {"observed_min", "dissipated", "damping_fraction", "saturation"})
    if (!Field(j, key, where).is_array() || j[key].size() != 2)
      throw ConfigError(where + "." + key + ": expected [leader, follower], found " + j[key].dump());
  for (int side = 0; side < 2; ++side) {
    const std::string at = where + "[" + std::to_string(side) + "]";
    m.observed_min[side] = ExactDouble(j["observed_min"][side], at + ".observed_min");
    m.dissipated[side] = ExactDouble(j["dissipated"][side], at + ".dissipated");
    m.damping_fraction[side] = ExactDouble(j["damping_fraction"][side], at + ".damping_fraction");
    m.saturation[side].fraction = ExactVector<Eigen::VectorXd>(j["saturation"][side], "fraction", at + ".saturation");
    m.saturation[side].seconds = ExactVector<Eigen::VectorXd>(j["saturation"][side], "seconds", at + ".saturation");
  }
  return m;
}

json DoorSweepCellJson(const DoorSweepCell& c) {
  json j = {{"stiffness", ExactNumber(c.stiffness)}, {"damping", ExactNumber(c.damping)}, {"mass", ExactNumber(c.mass)},
            {"controller", c.controller},          {"gain_name", c.gain_name},         {"nominal_gain", ExactNumber(c.nominal_gain)},
            {"margin", ExactNumber(c.margin)},     {"margin_is_top", c.margin_is_top}, {"nominal_stable", c.nominal_stable},
            {"runs", json::array()}};
  for (const DoorSweepRun& r : c.runs)
    j["runs"].push_back({{"gain", ExactNumber(r.gain)}, {"stable", r.stable}, {"faults", r.faults},
                         {"max_separation", ExactNumber(r.max_separation)}, {"end_time", ExactNumber(r.end_time)},
                         {"fault", r.fault}});
  return j;
}

DoorSweepCell DoorSweepCellFromJson(const json& j, const std::string& where) {
  DoorSweepCell c;
  c.stiffness = Number(j, "stiffness", where);
  c.damping = Number(j, "damping", where);
  c.mass = Number(j, "mass", where);
  c.controller = Text(j, "controller", where);
  c.gain_name = Text(j, "gain_name", where);
  c.nominal_gain = Number(j, "nominal_gain", where);
  c.margin = Number(j, "margin", where);
  c.margin_is_top = Flag(j, "margin_is_top", where);
  c.nominal_stable = Flag(j, "nominal_stable", where);
  const json& runs = Field(j, "runs", where);
  if (!runs.is_array()) throw ConfigError(where + ".runs: expected an array, found " + runs.dump());
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string at = where + ".runs[" + std::to_string(i) + "]";
    DoorSweepRun r;
    r.gain = Number(runs[i], "gain", at);
    r.stable = Flag(runs[i], "stable", at);
    r.faults = Integer(runs[i], "faults", at);
    r.max_separation = Number(runs[i], "max_separation", at);
    r.end_time = Number(runs[i], "end_time", at);
    r.fault = Text(runs[i], "fault", at);
    c.runs.push_back(r);
  }
  return c;
}

std::string ConfigurationHash(const json& configuration) { return Hex(Fnv1a(configuration.dump())); }

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return Hex(Fnv1a(bytes.str()));
}

void WriteShardManifest(const std::string& dir, const ShardManifest& m) {
  fs::create_directories(dir);
  json j;
  j["command"] = m.command;
  j["options"] = m.options;
  j["configuration_hash"] = m.hash;
  j["shard"] = {{"index", m.shard.index}, {"count", m.shard.count}};
  j["job_count"] = m.job_count;
  j["wall_seconds"] = m.wall_seconds;
  j["jobs"] = json::array();
  for (size_t k = 0; k < m.jobs.size(); ++k)
    j["jobs"].push_back({{"index", m.jobs[k]}, {"name", m.job_names[k]}, {"result", m.results[k]}});
  WriteFileAtomically((fs::path(dir) / "shard.json").string(), j.dump(1) + "\n");
}

std::vector<ShardManifest> ReadShards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw ConfigError("merge: expected at least one shard folder, found none");
  std::vector<ShardManifest> shards;
  for (const std::string& dir : dirs) {
    const std::string file = (fs::path(dir) / "shard.json").string();
    std::ifstream in(file);
    if (!in)
      throw ConfigError(dir + ": no shard.json (expected the --out folder of a run with --shard K/N, finished without error)");
    json j;
    try {
      j = json::parse(in);
    } catch (const json::exception& e) {
      throw ConfigError(file + ": not JSON (" + std::string(e.what()) + ")");
    }
    ShardManifest m;
    m.dir = dir;
    m.command = Text(j, "command", file);
    m.options = Field(j, "options", file);
    m.hash = Text(j, "configuration_hash", file);
    m.shard.index = Integer(Field(j, "shard", file), "index", file + ": shard");
    m.shard.count = Integer(Field(j, "shard", file), "count", file + ": shard");
    m.job_count = Integer(j, "job_count", file);
    m.wall_seconds = Number(j, "wall_seconds", file);
    for (const json& job : Field(j, "jobs", file)) {
      m.jobs.push_back(Integer(job, "index", file + ": jobs"));
      m.job_names.push_back(Text(job, "name", file + ": jobs"));
      m.results.push_back(Field(job, "result", file + ": jobs"));
    }
    if (m.shard.count < 1 || m.shard.index < 1 || m.shard.index > m.shard.count)
      throw ConfigError(file + ": shard: expected K/N with 1 <= K <= N, found " + m.shard.ToString());
    if (m.jobs != ShardJobs(m.job_count, m.shard))
      throw ConfigError(file + ": expected the " + std::to_string(ShardJobs(m.job_count, m.shard).size()) +
                        " jobs of shard " + m.shard.ToString() + " of " + std::to_string(m.job_count) + ", found " +
                        std::to_string(m.jobs.size()) + " (an incomplete or edited shard)");
    shards.push_back(std::move(m));
  }
  const ShardManifest& first = shards.front();
  std::map<int, std::string> seen;
  for (const ShardManifest& m : shards) {
    if (m.command != first.command)
      throw ConfigError("merge: " + m.dir + " is a shard of `s4c " + m.command + "`, " + first.dir + " of `s4c " +
                        first.command + "`: shards of one command only");
    if (m.hash != first.hash || m.job_count != first.job_count) {
      std::string differ;
      for (const auto& [key, value] : m.options.items())
        if (!first.options.contains(key) || first.options[key] != value) differ += (differ.empty() ? "" : ", ") + key;
      for (const auto& [key, value] : first.options.items())
        if (!m.options.contains(key)) differ += (differ.empty() ? "" : ", ") + key;
      throw ConfigError("merge: " + m.dir + " and " + first.dir + " ran different configurations (hash " + m.hash + " vs " +
                        first.hash + "; " +
                        (differ.empty() ? "same options, so a scenario file changed between them"
                                        : "options differ: " + differ) +
                        ")");
    }
    if (m.shard.count != first.shard.count)
      throw ConfigError("merge: " + m.dir + " is shard " + m.shard.ToString() + ", " + first.dir + " shard " +
                        first.shard.ToString() + ": expected shards of one split (the same N)");
    const auto [at, fresh] = seen.emplace(m.shard.index, m.dir);
    if (!fresh)
      throw ConfigError("merge: shard " + m.shard.ToString() + " given twice: " + at->second + " and " + m.dir);
  }
  std::string missing;
  for (int k = 1; k <= first.shard.count; ++k)
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(first.shard.count);
  if (!missing.empty()) throw ConfigError("merge: missing shard " + missing + " (given: " + std::to_string(shards.size()) + " of " +
                                          std::to_string(first.shard.count) + ")");
  std::sort(shards.begin(), shards.end(), [](const ShardManifest& a, const ShardManifest& b) { return a.shard.index < b.shard.index; });
  return shards;
}

std::vector<json> MergedResults(const std::vector<ShardManifest>& shards) {
  std::vector<json> results(static_cast<size_t>(shards.front().job_count));
  for (const ShardManifest& m : shards)
    for (size_t k = 0; k < m.jobs.size(); ++k) results[static_cast<size_t>(m.jobs[k])] = m.results[k];
  return results;
}

void CopyShardFiles(const std::vector<ShardManifest>& shards, const std::string& subfolder, const std::string& out) {
  for (const ShardManifest& m : shards) {
    const fs::path from = fs::path(m.dir) / subfolder;
    if (!fs::exists(from)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(from)) {
      const fs::path to = fs::path(out) / subfolder / fs::relative(entry.path(), from);
      if (entry.is_directory())
        fs::create_directories(to);
      else {
        fs::create_directories(to.parent_path());
        fs::copy_file(entry.path(), to, fs::copy_options::overwrite_existing);
      }
    }
  }
}

}  // namespace s4c::scenarios
