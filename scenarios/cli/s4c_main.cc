// s4c: the command line of the testbed. `s4c --help` lists the commands; each has --help.

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/delay_sweep.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/identification_report.h>
#include <s4c/scenarios/parameter_file.h>
#include <s4c/scenarios/progress.h>
#include <s4c/scenarios/replay.h>
#include <s4c/scenarios/reproduce.h>
#include <s4c/scenarios/settings.h>
#include <s4c/scenarios/shard.h>
#include <s4c/scenarios/soak.h>
#include <s4c/scenarios/stability.h>
#include <s4c/hw/cli_flags.h>
#include <s4c/sim/mjcf_from_urdf.h>
#include <s4c/sim/offscreen_renderer.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <urdf_model/model.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <utility>

#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace s4c::scenarios {
namespace {

// --- model selection shared by the `model` commands ---------------------------------------

struct ModelArgs {
  std::string path;  // URDF or arm YAML
  std::string base, tip, controlled, locked;

  void Add(CLI::App* cmd) {
    cmd->add_option("model", path, "URDF file, or an arm file (models/wam/*.yaml) naming URDF and chain")
        ->required();
    cmd->add_option("--base", base, "base link (default: the arm file's, else the URDF root)");
    cmd->add_option("--tip", tip, "tip link (default: the arm file's, else the only leaf link)");
    cmd->add_option("--controlled", controlled,
                    "controlled joints, base to tip, comma-separated (default: all movable on the path)");
    cmd->add_option("--lock", locked, "locked joints as name=position,... [rad or m]");
  }

  RobotModel Load(std::string* urdf_path) const {
    ChainSpec chain;
    std::string file = ModelPath(path);
    const std::string ext = fs::path(file).extension().string();
    if (ext == ".yaml" || ext == ".yml") {
      const ArmFile arm = LoadArmFile(file);
      chain = arm.chain;
      file = arm.urdf_path;
    }
    *urdf_path = file;
    auto urdf = ParseUrdfFile(file);
    if (!base.empty()) chain.base_link = base;
    if (!tip.empty()) chain.tip_link = tip;
    if (chain.base_link.empty()) chain.base_link = urdf->getRoot()->name;
    if (chain.tip_link.empty()) {
      std::vector<std::string> leaves;
      for (const auto& [name, link] : urdf->links_)
        if (link->child_joints.empty()) leaves.push_back(name);
      if (leaves.size() != 1) {
        std::string names;
        for (const auto& l : leaves) names += (names.empty() ? "" : ", ") + l;
        throw ConfigError(file + ": the URDF branches; choose the chain's end with --tip (leaf links: " + names + ")");
      }
      chain.tip_link = leaves[0];
    }
    if (!controlled.empty()) {
      chain.controlled_joints = SplitList(controlled);
    }
    if (!locked.empty()) {
      std::set<std::string> flagged;
      for (const std::string& item : SplitList(locked)) {
        const auto eq = item.find('=');
        const std::string name = item.substr(0, eq);
        if (eq == std::string::npos || name.empty())
          throw ConfigError("--lock: expected name=position, found '" + item + "'");
        const JointVector position = ParseVector(item.substr(eq + 1), "--lock " + name);
        if (position.size() != 1)  // "wam_j4=" must not read as 0
          throw ConfigError("--lock " + name + ": expected one position [rad or m], found '" + item.substr(eq + 1) + "'");
        if (!flagged.insert(name).second)
          throw ConfigError("--lock: expected each joint once, found '" + name + "' twice");
        chain.locked_joints[name] = position(0);  // over the arm file's, if it locks it too
      }
    }
    RobotModel model = RobotModel::FromUrdf(*urdf, chain, file);
    // The library freezes a movable joint that is neither controlled nor locked at 0; from the
    // command line that is almost always a joint forgotten in --controlled, so it is refused.
    std::string forgotten;
    for (const auto& l : model.locked_joints())
      if (l.type != "fixed" && !chain.locked_joints.count(l.name)) forgotten += (forgotten.empty() ? "" : ", ") + l.name;
    if (!forgotten.empty())
      throw ConfigError(std::string(controlled.empty() ? "the chain" : "--controlled") +
                        ": expected every movable joint controlled or locked, found " + forgotten +
                        " in neither (add them to --controlled, or --lock name=position)");
    return model;
  }
};

int ModelInfo(const ModelArgs& args, bool as_json) {
  std::string urdf_path;
  const RobotModel model = args.Load(&urdf_path);
  const auto& spec = model.spec();
  if (as_json) {
    json j;
    j["name"] = model.name();
    j["urdf"] = urdf_path;
    j["base_link"] = spec.base_link;
    j["tip_link"] = spec.tip_link;
    j["dof"] = model.dof();
    j["moving_mass_kg"] = model.moving_mass();
    for (int k = 0; k < model.dof(); ++k) {
      const auto& jt = model.joints()[k];
      const auto& b = model.bodies()[k];
      j["controlled_joints"].push_back(
          {{"name", jt.name}, {"type", jt.type == JointType::kRevolute ? "revolute" : "prismatic"},
           {"lower", jt.continuous ? json(nullptr) : json(jt.lower)},
           {"upper", jt.continuous ? json(nullptr) : json(jt.upper)},
           {"velocity_limit", jt.velocity_limit}, {"effort_limit", jt.effort_limit},
           {"viscous_friction", jt.viscous_friction},
           {"body_mass_kg", b.inertia.mass}});
    }
    j["locked_joints"] = json::array();
    for (const auto& l : model.locked_joints())
      if (l.type != "fixed")
        j["locked_joints"].push_back({{"name", l.name}, {"type", l.type}, {"position", l.position},
                                      {"on_path", l.on_path}});
    for (const auto& l : model.links())
      j["links"].push_back({{"name", l.name}, {"body", l.body}, {"mass_kg", l.mass}});
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s  (%s)\n", model.name().c_str(), urdf_path.c_str());
  std::printf("chain %s -> %s: %d controlled joints, gravity (%g %g %g) m/s^2 in the base frame\n",
              spec.base_link.c_str(), spec.tip_link.c_str(), model.dof(), spec.gravity.x(),
              spec.gravity.y(), spec.gravity.z());
  std::printf("\ncontrolled joints\n  %-3s %-12s %-10s %9s %9s %9s %9s %10s\n", "#", "name", "type",
              "lower", "upper", "vel", "effort", "fv");
  for (int k = 0; k < model.dof(); ++k) {
    const auto& jt = model.joints()[k];
    std::printf("  %-3d %-12s %-10s %9.4f %9.4f %9.3g %9.3g %10.3g\n", k + 1, jt.name.c_str(),
                jt.continuous ? "continuous" : jt.type == JointType::kRevolute ? "revolute" : "prismatic",
                jt.lower, jt.upper, jt.velocity_limit, jt.effort_limit, jt.viscous_friction);
  }
  std::printf("\nlocked joints (frozen, merged into the body above them)\n");
  int locked = 0;
  for (const auto& l : model.locked_joints())
    if (l.type != "fixed") {
      std::printf("  %-12s %-10s at %8.4f %s\n", l.name.c_str(), l.type.c_str(), l.position,
                  l.on_path ? "(on the path)" : "(side branch)");
      ++locked;
    }
  if (!locked) std::printf("  none\n");
  std::printf("\nmoving bodies (links merged into each)\n");
  for (int k = 0; k < model.dof(); ++k) {
    const BodyInertia& I = model.bodies()[k].inertia;
    const Eigen::Vector3d c = I.com();
    std::string names;
    for (const auto& l : model.links())
      if (l.body == k && l.mass > 0) names += (names.empty() ? "" : ", ") + l.name + " " + Num(l.mass, 4) + " kg";
    std::printf("  %d  %8.4f kg  com (%.4f, %.4f, %.4f) m  <- %s\n", k + 1, I.mass, c.x(), c.y(), c.z(),
                names.empty() ? "massless" : names.c_str());
  }
  std::printf("\nmoving mass %.4f kg\n", model.moving_mass());
  return 0;
}

int ModelId(const ModelArgs& args, const std::string& q_text, const std::string& dq_text,
            const std::string& ddq_text, bool as_json) {
  std::string urdf_path;
  const RobotModel model = args.Load(&urdf_path);
  const int n = model.dof();
  auto vec = [n](const std::string& text, const char* what) {
    if (text.empty()) return JointVector(JointVector::Zero(n));
    JointVector v = ParseVector(text, what);
    if (v.size() != n)
      throw ConfigError(std::string(what) + ": expected " + std::to_string(n) +
                        " values (one per controlled joint), found " + std::to_string(v.size()));
    return v;
  };
  const JointVector q = vec(q_text, "--q"), dq = vec(dq_text, "--dq"), ddq = vec(ddq_text, "--ddq");
  DynamicsWorkspace ws(model);
  JointVector tau, g;
  if (InverseDynamics(model, ws, q, dq, ddq, &tau) != Status::kOk ||
      GravityTorque(model, ws, q, &g) != Status::kOk)
    throw Error("inverse dynamics failed (non-finite result)");
  if (as_json) {
    json j;
    j["model"] = model.name();
    j["urdf"] = urdf_path;
    for (const auto& jt : model.joints()) j["joints"].push_back(jt.name);
    j["q"] = JsonArray(q);
    j["dq"] = JsonArray(dq);
    j["ddq"] = JsonArray(ddq);
    j["tau"] = JsonArray(tau);
    j["gravity_torque"] = JsonArray(g);
    j["units"] = {{"q", "rad"}, {"dq", "rad/s"}, {"ddq", "rad/s^2"}, {"tau", "N m"}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: tau = M(q) ddq + b(q, dq) dq + g(q) + F_v dq\n", model.name().c_str());
  std::printf("  %-12s %10s %10s %10s %12s %12s\n", "joint", "q", "dq", "ddq", "tau [N m]", "g(q) [N m]");
  for (int k = 0; k < n; ++k)
    std::printf("  %-12s %10.4f %10.4f %10.4f %12.5f %12.5f\n", model.joints()[k].name.c_str(), q(k),
                dq(k), ddq(k), tau(k), g(k));
  return 0;
}

int ModelMjcf(const ModelArgs& args, const std::string& prefix, bool fragment) {
  std::string urdf_path;
  const RobotModel model = args.Load(&urdf_path);
  auto urdf = ParseUrdfFile(urdf_path);
  const sim::ArmMjcf out = sim::ArmMjcfFromUrdf(*urdf, model, ArmPlant::Ideal(model.dof()), prefix);
  for (const auto& w : out.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::cout << (fragment ? out.xml : sim::StandaloneMjcf(out, model.name()));
  return 0;
}

int BaseParams(const ModelArgs& args, const std::string& terms, bool as_json) {
  std::string urdf_path;
  const RobotModel model = args.Load(&urdf_path);
  Regressor regressor(model, ParseRegressorOptions(terms));
  const BaseParameters base = ComputeBaseParameters(regressor);
  if (as_json) {
    json j;
    j["model"] = model.name();
    j["terms"] = regressor.options().ToString();
    j["standard"] = regressor.cols();
    j["count"] = base.count();
    j["base_parameters"] = base.names;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s, terms %s: %d base parameters of %d standard\n", model.name().c_str(),
              regressor.options().ToString().c_str(), base.count(), regressor.cols());
  std::printf("(standard parameters per joint k, in body k's frame: Lkxx..Lkzz inertia about the origin, "
              "lkx..lkz first moment, mk mass, Fvk viscous%s%s%s)\n",
              regressor.options().coulomb ? ", Fck Coulomb" : "", regressor.options().offset ? ", offk offset" : "",
              regressor.options().armature ? ", Iak armature" : "");
  for (int i = 0; i < base.count(); ++i) std::printf("  %2d  %s\n", i + 1, base.names[i].c_str());
  return 0;
}

// `s4c identify`: the options bind to the fields of `config`, whose defaults are the only ones;
// the arms to identify, the terms as typed, and where to write are the command's own.
struct IdentifyArgs {
  IdentificationConfig config;
  std::string arms = "both", out = "results/identify", params_dir = "";
  std::string terms = config.regressor.ToString();
};

// The command line as typed, for AsTyped: main sets it before parsing.
std::vector<std::string> g_argv;

// A Validate's problem about a flag ends "found <the value reformatted>" (1e9 printed as
// 1000000000): the user typed the flag, so the value is echoed as typed, the last one given.
std::string AsTyped(const std::string& problem, const std::string& flag) {
  const auto at = problem.rfind(", found ");
  if (at == std::string::npos) return problem;
  std::string typed;
  for (size_t i = 0; i < g_argv.size(); ++i) {
    if (g_argv[i] == flag && i + 1 < g_argv.size()) typed = g_argv[i + 1];
    else if (g_argv[i].rfind(flag + "=", 0) == 0) typed = g_argv[i].substr(flag.size() + 1);
  }
  const std::string rest = problem.substr(at + 8);
  const auto end = rest.find_first_of(" ;(");
  // Only a number for a number: a list flag's problem is about one element, and a word is
  // already quoted as typed.
  const std::string found = rest.substr(0, end);
  char* stop = nullptr;
  std::strtod(found.c_str(), &stop);
  if (typed.empty() || typed.find(',') != std::string::npos || found.empty() || *stop != '\0') return problem;
  return problem.substr(0, at + 8) + typed + (end == std::string::npos ? "" : rest.substr(end));
}

// Runs `validate` (a struct's own Validate). A FieldError about a field that a command-line flag
// set is reported as the flag's ("--trials: expected >= 1, found 0"); any other names `file`.
void ValidateFlags(const std::string& file, const std::function<void()>& validate,
                   const std::vector<std::pair<const void*, const char*>>& flags) {
  try {
    validate();
  } catch (const FieldError& e) {
    for (const auto& [field, flag] : flags)
      if (field == e.field()) throw ConfigError(std::string(flag) + ": " + AsTyped(e.problem(), flag));
    throw ConfigError(file + ": " + e.what());
  }
}

int Identify(const std::string& scene, const IdentifyArgs& a) {
  std::vector<std::string> arms;
  if (a.arms == "both")
    arms = {"leader", "follower"};
  else
    arms = {a.arms};
  const std::string params_dir = a.params_dir.empty() ? (fs::path(ModelsDir()) / "ident").string() : a.params_dir;
  std::vector<IdentificationResult> results;
  std::vector<std::string> files;
  for (const auto& arm : arms) {
    IdentificationConfig c = a.config;
    c.scene = scene;
    c.arm = arm;
    c.regressor = ParseRegressorOptions(a.terms);
    ValidateFlags(scene, [&] { c.Validate(); },
                  {{&c.duration, "--duration"},
                   {&c.validation_trajectories, "--validation"},
                   {&c.validation_duration, "--validation-duration"},
                   {&c.excitation.max_evaluations, "--max-evaluations"},
                   {&c.excitation.max_seconds, "--max-seconds"}});
    Progress progress("identify " + arm);
    results.push_back(RunIdentification(c, [&](double fraction, const std::string& stage) { progress.Update(fraction, stage); }));
    progress.Finish();
    const std::string suffix = results.back().regressor_options.coulomb ? "_coulomb" : "";
    const std::string file = (fs::path(params_dir) / (arm + suffix + ".yaml")).string();
    WriteParameterFile(file, results.back());
    // Said at once: should the report fail later, the parameter files written are known.
    std::printf("wrote %s\n", file.c_str());
    files.push_back(file);
  }
  const std::string note = WriteIdentificationReport(a.out, results, files);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("Table I, validation NRMSE per joint, mean (std) %% (OLS):\n%s", TableOne(results, false).c_str());
  if (results[0].has_feasible) std::printf("feasible estimate:\n%s", TableOne(results, true).c_str());
  std::printf("wrote %s/report.md\n", a.out.c_str());
  return 0;
}

// -j and --shard of the multi-trial commands (scenarios/jobs.h).
struct JobArgs {
  int workers = 0;    // 0: every core
  std::string shard;  // K/N, empty: the whole run

  void Add(CLI::App* cmd, bool shards) {
    cmd->add_option("-j,--jobs", workers,
                    "trials run side by side, one thread and World each (0: every core); the results do not depend on it")
        ->capture_default_str();
    if (shards)
      cmd->add_option("--shard", shard,
                      "run only shard K of N of the job list (job i belongs to shard (i mod N) + 1) and write its "
                      "results and shard.json to --out, for `s4c merge` (docs/parallel.md)");
  }
  Parallel Resolve() const { return {ResolveWorkers(workers), ParseShard(shard)}; }
};

// The resolved configuration of a sharded command, whose hash tells shards of one run from
// shards of another: the command, its options, per scenario file its bytes' hash and settings,
// and the names of every job. Not where a file resolved: hosts may install the data elsewhere.
json Configuration(const std::string& command, const json& options, const json& settings,
                   const std::vector<std::string>& files, const std::vector<std::string>& jobs) {
  json hashes = json::array();
  for (const auto& f : files) hashes.push_back(FileHash(f));
  return {{"command", command}, {"options", options}, {"settings", settings}, {"file_hashes", hashes}, {"jobs", jobs}};
}

// A shard's shard.json, and what to do next.
void WriteShard(const std::string& out, const std::string& command, const json& options, const json& configuration,
                const Parallel& p, int job_count, const std::vector<std::string>& names, const std::vector<json>& results,
                double wall_seconds) {
  ShardManifest m;
  m.command = command;
  m.options = options;
  m.hash = ConfigurationHash(configuration);
  m.shard = p.shard;
  m.job_count = job_count;
  m.jobs = ShardJobs(job_count, p.shard);
  for (const int i : m.jobs) m.job_names.push_back(names[static_cast<size_t>(i)]);
  m.results = results;
  m.wall_seconds = wall_seconds;
  WriteShardManifest(out, m);
  std::printf("%s: shard %s, %zu of %d jobs in %.1f s; wrote %s/shard.json (combine the %d shards with `s4c merge --out DIR "
              "SHARD_DIR...`)\n",
              command.c_str(), p.shard.ToString().c_str(), m.jobs.size(), job_count, wall_seconds, out.c_str(), p.shard.count);
}

// The shards' configuration must be the one their options resolve to now.
void CheckShardsMatch(const std::vector<ShardManifest>& shards, const json& configuration) {
  const std::string now = ConfigurationHash(configuration);
  if (now != shards.front().hash)
    throw ConfigError("merge: the shards ran configuration " + shards.front().hash + ", their options resolve to " + now +
                      " here (a scenario file, or the data folder, differs from where the shards ran)");
}

double LongestShard(const std::vector<ShardManifest>& shards) {
  double wall = 0;
  for (const auto& m : shards) wall = std::max(wall, m.wall_seconds);
  return wall;
}

// What `s4c evaluate` may set in every scenario file it reads; unset: the file's value.
struct EvaluateOverrides {
  std::optional<int> trials;
  std::optional<double> duration;          // [s]
  std::optional<std::string> controllers;  // "a,b" or "a b"
  std::optional<std::string> implementation;  // paper or group: every setting it switches
};

std::vector<ExperimentConfig> EvaluationExperiments(const std::vector<std::string>& files, const EvaluateOverrides& set,
                                                    const std::string& parameters_dir, const std::string& group_logs) {
  std::vector<ExperimentConfig> experiments;
  for (const auto& f : files) {
    ExperimentConfig e = LoadExperiment(ModelPath(f));
    if (set.trials) e.trials = *set.trials;
    if (set.duration) e.duration = *set.duration;
    if (set.controllers) e.controllers = SplitList(*set.controllers);
    if (set.implementation) {
      Implementation impl = Implementation::kPaper;
      TryParseEnum(*set.implementation, &impl);  // the option's check admits only the names
      SetImplementation(&e, impl);
      if (impl == Implementation::kGroup) e.name += kGroupImplementationSuffix;
    }
    e.bilateral.parameters_dir = parameters_dir;
    e.group_log_dir = group_logs;
    ValidateFlags(e.file, [&] { e.Validate(); },
                  {{&e.trials, "--trials"}, {&e.duration, "--duration"}, {&e.controllers, "--controllers"}});
    experiments.push_back(e);
  }
  return experiments;
}

json EvaluateOptionsJson(const std::vector<std::string>& files, const EvaluateOverrides& set, const std::string& group_logs) {
  json o = {{"scenarios", files}, {"group_logs", group_logs}};
  o["trials"] = set.trials ? json(*set.trials) : json();
  o["duration"] = set.duration ? json(*set.duration) : json();
  o["controllers"] = set.controllers ? json(*set.controllers) : json();
  o["implementation"] = set.implementation ? json(*set.implementation) : json();
  return o;
}

json EvaluateConfiguration(const std::vector<ExperimentConfig>& experiments, const json& options) {
  json settings = json::array();
  std::vector<std::string> files;
  for (const auto& e : experiments) {
    settings.push_back({{"name", e.name}, {"settings", SettingsJson(e)}});
    files.push_back(e.file);
  }
  return Configuration("evaluate", options, settings, files, EvaluationJobNames(experiments));
}

int Evaluate(const std::vector<std::string>& files, const std::string& out, const EvaluateOverrides& set,
             const std::string& parameters_dir = "", const std::string& group_logs = "", const JobArgs& jobs = {}) {
  const std::vector<ExperimentConfig> experiments = EvaluationExperiments(files, set, parameters_dir, group_logs);
  const Parallel parallel = jobs.Resolve();
  Progress progress("evaluate");
  const EvaluationResult r = RunEvaluation(experiments, out, progress.Steps(), parallel);
  progress.Finish();
  if (!parallel.shard.whole()) {
    const json options = EvaluateOptionsJson(files, set, group_logs);
    std::vector<json> results;
    for (size_t e = 0; e < r.trials.size(); ++e)
      for (const TrialMetrics& t : r.trials[e]) {
        const auto frame = r.end_frames[e].find(t.controller);
        const bool first = t.magnitude == 0 && t.trial == 0 && frame != r.end_frames[e].end();
        results.push_back({{"metrics", TrialMetricsJson(t)}, {"end_frame", first ? frame->second : ""}});
      }
    const std::vector<std::string> names = EvaluationJobNames(experiments);
    WriteShard(out, "evaluate", options, EvaluateConfiguration(experiments, options), parallel, static_cast<int>(names.size()),
               names, results, r.wall_seconds);
    return 0;
  }
  const std::string note = WriteEvaluationReport(out, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("evaluated %zu experiments in %.1f s; wrote %s/report.md, metrics.json, trials/\n", experiments.size(),
              r.wall_seconds, out.c_str());
  return 0;
}

// The shards' options as an evaluation's overrides.
EvaluateOverrides EvaluateOverridesFromJson(const json& o) {
  EvaluateOverrides set;
  if (o.value("trials", json()).is_number_integer()) set.trials = o["trials"].get<int>();
  if (o.value("duration", json()).is_number()) set.duration = o["duration"].get<double>();
  if (o.value("controllers", json()).is_string()) set.controllers = o["controllers"].get<std::string>();
  if (o.value("implementation", json()).is_string()) set.implementation = o["implementation"].get<std::string>();
  return set;
}

int MergeEvaluate(const std::vector<ShardManifest>& shards, const std::string& out) {
  const json& options = shards.front().options;
  const std::vector<std::string> files = options.value("scenarios", std::vector<std::string>{});
  const std::string group_logs = options.value("group_logs", "");
  const std::vector<ExperimentConfig> experiments = EvaluationExperiments(files, EvaluateOverridesFromJson(options), "", group_logs);
  CheckShardsMatch(shards, EvaluateConfiguration(experiments, options));
  const std::vector<json> results = MergedResults(shards);
  EvaluationResult r;
  r.experiments = experiments;
  r.trials.resize(experiments.size());
  r.end_frames.resize(experiments.size());
  size_t job = 0;
  for (size_t e = 0; e < experiments.size(); ++e) {
    const size_t count = experiments[e].controllers.size() * static_cast<size_t>(experiments[e].magnitudes()) *
                         static_cast<size_t>(experiments[e].trials);
    for (size_t k = 0; k < count; ++k, ++job) {
      const std::string where = "shard job " + std::to_string(job);
      const TrialMetrics t = TrialMetricsFromJson(results[job].value("metrics", json()), where);
      const std::string frame = results[job].value("end_frame", "");
      if (!frame.empty()) r.end_frames[e][t.controller] = frame;
      r.trials[e].push_back(t);
    }
  }
  r.wall_seconds = LongestShard(shards);
  CopyShardFiles(shards, "trials", out);
  const std::string note = WriteEvaluationReport(out, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("merged %zu shards of evaluate (%zu trials); wrote %s/report.md, metrics.json, trials/\n", shards.size(),
              results.size(), out.c_str());
  return 0;
}

// What `s4c door` may set in the door scenario file; unset: the file's value.
struct DoorOverrides {
  std::optional<std::string> controllers;  // "a,b" or "a b"
  std::optional<double> duration;          // [s]
  std::optional<std::string> camera;
};

int Door(const std::string& file, const std::string& out, const DoorOverrides& set, bool render,
         const std::string& parameters_dir = "", const JobArgs& jobs = {}) {
  DoorStudyConfig c = LoadDoorStudy(ModelPath(file));
  c.settings.bilateral.parameters_dir = parameters_dir;
  if (set.controllers) c.settings.controllers = SplitList(*set.controllers);
  if (set.duration) c.duration = *set.duration;
  if (set.camera) {  // one camera for the video and every key frame
    c.render.camera = *set.camera;
    c.render.also.clear();
    c.render.key_frames = {};
  }
  ValidateFlags(c.file, [&] { c.Validate(); },
                {{&c.settings.controllers, "--controllers"}, {&c.duration, "--duration"}});
  const Parallel parallel = jobs.Resolve();
  Progress progress("door");
  const DoorStudyResult r =
      RunDoorStudy(c, out, render, [&](double f, const std::string& l) { progress.Update(f, l); }, parallel);
  progress.Finish();
  if (!r.render_note.empty()) std::fprintf(stderr, "note: %s\n", r.render_note.c_str());
  const std::string note = WriteDoorReport(out, c, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("door study: %zu controllers in %.1f s (%.0f simulated s); wrote %s/report.md\n", r.metrics.size(),
              r.wall_seconds, r.simulated_seconds, out.c_str());
  return 0;
}

// `s4c soak`: exit 0 when every run passed, 1 when one failed its checks (the summary says
// which), 2 on an error.
int Soak(SoakOptions o, const std::string& controllers, const std::string& parts, bool fixed_hand,
         const std::string& out) {
  if (!controllers.empty()) o.controllers = SplitList(controllers);
  if (!parts.empty()) o.parts = SplitList(parts);
  o.randomize_hand = !fixed_hand;
  o.Validate();
  Progress progress("soak");
  const SoakResult r = RunSoak(o, [&](double f, const std::string& l) { progress.Update(f, l); });
  progress.Finish();
  WriteSoak(out, r);
  std::printf("soak: %s; %zu runs, %.0f simulated s in %.1f s, peak memory %.1f MB; wrote %s/soak.md, soak.json\n",
              r.passed() ? "passed" : "FAILED", r.runs.size(), o.duration * static_cast<double>(r.runs.size()),
              r.wall_seconds, r.peak_rss_mb, out.c_str());
  return r.passed() ? 0 : 1;
}

// The sweep as its options resolve: the scenario, every value checked before the first run.
struct SweepSetup {
  ExperimentConfig experiment;
  std::vector<double> values;
};

SweepSetup ResolveSweep(const std::string& file, const std::string& parameter, const std::string& values_text,
                        const std::string& controller, int magnitude) {
  const ExperimentConfig e = LoadExperiment(ModelPath(file));
  const std::vector<double> values = ParseNumbers(values_text, "--values", limits::kMaxSweepValues);
  if (values.empty()) throw ConfigError("--values: expected at least one value, found none");
  if (magnitude < 0 || magnitude >= e.magnitudes())
    throw ConfigError("--magnitude: expected 0 to " + std::to_string(e.magnitudes() - 1) + " (the magnitudes of " + e.file +
                      "), found " + std::to_string(magnitude));
  if (!IsRegisteredController(controller)) {
    std::string names;
    for (const auto& n : ControllerNames()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError("--controller: expected one of " + names + ", found '" + controller + "'");
  }
  // Every value checked before the first run, not when its turn comes.
  for (size_t i = 0; i < values.size(); ++i) {
    ExperimentConfig at = e;
    if (parameter == "cf")
      SetForceGain(&at, values[i]);
    else
      SetAccelerationScale(&at, values[i]);
    try {
      at.Validate();
    } catch (const FieldError& error) {
      throw ConfigError("--values[" + std::to_string(i) + "]: " + parameter + " = " + FormatNumber(values[i]) + ": " +
                        error.problem());
    }
  }
  return {e, values};
}

json SweepOptionsJson(const std::string& file, const std::string& parameter, const std::string& values_text,
                      const std::string& controller, int magnitude) {
  return {{"scenario", file}, {"parameter", parameter}, {"values", values_text}, {"controller", controller}, {"magnitude", magnitude}};
}

json SweepConfiguration(const SweepSetup& s, const std::string& parameter, const json& options) {
  return Configuration("sweep", options, {{"name", s.experiment.name}, {"settings", SettingsJson(s.experiment)}, {"values", s.values}},
                       {s.experiment.file}, SweepJobNames(parameter, s.values));
}

int Sweep(const std::string& file, const std::string& parameter, const std::string& values_text,
          const std::string& controller, int magnitude, const std::string& out, const JobArgs& jobs = {}) {
  const SweepSetup setup = ResolveSweep(file, parameter, values_text, controller, magnitude);
  const Parallel parallel = jobs.Resolve();
  Progress progress("sweep " + parameter);
  const auto start = std::chrono::steady_clock::now();
  const auto points = RunSweep(setup.experiment, controller, parameter, setup.values, magnitude, progress.Count(parameter), parallel);
  progress.Finish();
  if (!parallel.shard.whole()) {
    std::vector<json> results;
    for (const SweepPoint& p : points) results.push_back({{"value", ExactNumber(p.value)}, {"metrics", TrialMetricsJson(p.metrics)}});
    const json options = SweepOptionsJson(file, parameter, values_text, controller, magnitude);
    WriteShard(out, "sweep", options, SweepConfiguration(setup, parameter, options), parallel,
               static_cast<int>(setup.values.size()), SweepJobNames(parameter, setup.values), results,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
  }
  std::printf("%s", WriteSweepReport(out, setup.experiment, controller, parameter, points, magnitude).c_str());
  return 0;
}

int MergeSweep(const std::vector<ShardManifest>& shards, const std::string& out) {
  const json& o = shards.front().options;
  const std::string parameter = o.value("parameter", ""), controller = o.value("controller", "");
  const int magnitude = o.value("magnitude", 0);
  const SweepSetup setup = ResolveSweep(o.value("scenario", ""), parameter, o.value("values", ""), controller, magnitude);
  CheckShardsMatch(shards, SweepConfiguration(setup, parameter, o));
  std::vector<SweepPoint> points;
  const std::vector<json> results = MergedResults(shards);
  for (size_t i = 0; i < results.size(); ++i) {
    const std::string where = "shard job " + std::to_string(i);
    SweepPoint p;
    p.value = ExactDouble(results[i].value("value", json()), where + ".value");
    p.metrics = TrialMetricsFromJson(results[i].value("metrics", json()), where);
    points.push_back(p);
  }
  std::printf("%s", WriteSweepReport(out, setup.experiment, controller, parameter, points, magnitude).c_str());
  std::printf("merged %zu shards of sweep (%zu values) into %s\n", shards.size(), points.size(), out.c_str());
  return 0;
}

// What `s4c door-sweep` may set in the door file's sweep: block; unset: the file's value.
struct DoorSweepOverrides {
  bool quick = false;
  std::optional<std::string> stiffness, damping, mass, gains, controllers;  // comma-separated
  std::optional<double> duration;                                         // [s]
};

DoorStudyConfig ResolveDoorSweep(const std::string& file, const DoorSweepOverrides& set) {
  DoorStudyConfig c = LoadDoorStudy(ModelPath(file));
  if (set.quick) c.sweep = DoorSweepConfig::Quick();
  auto values = [](const std::string& text, const char* flag) { return ParseNumbers(text, flag, limits::kMaxSweepValues); };
  if (set.stiffness) c.sweep.stiffness = values(*set.stiffness, "--stiffness");
  if (set.damping) c.sweep.damping = values(*set.damping, "--damping");
  if (set.mass) c.sweep.mass = values(*set.mass, "--mass");
  if (set.gains) c.sweep.gains = values(*set.gains, "--gains");
  if (set.controllers) c.sweep.controllers = SplitList(*set.controllers);
  if (set.duration) c.sweep.duration = *set.duration;
  ValidateFlags(c.file, [&] { c.Validate(); },
                {{&c.sweep.stiffness, "--stiffness"}, {&c.sweep.damping, "--damping"}, {&c.sweep.mass, "--mass"},
                 {&c.sweep.gains, "--gains"}, {&c.sweep.controllers, "--controllers"}, {&c.sweep.duration, "--duration"}});
  return c;
}

json DoorSweepOptionsJson(const std::string& file, const DoorSweepOverrides& set) {
  json o = {{"scenario", file}, {"quick", set.quick}};
  const std::pair<const char*, const std::optional<std::string>*> lists[] = {
      {"stiffness", &set.stiffness}, {"damping", &set.damping}, {"mass", &set.mass}, {"gains", &set.gains}, {"controllers", &set.controllers}};
  for (const auto& [key, value] : lists) o[key] = *value ? json(**value) : json();
  o["duration"] = set.duration ? json(*set.duration) : json();
  return o;
}

DoorSweepOverrides DoorSweepOverridesFromJson(const json& o) {
  DoorSweepOverrides set;
  set.quick = o.value("quick", false);
  const std::pair<const char*, std::optional<std::string>*> lists[] = {
      {"stiffness", &set.stiffness}, {"damping", &set.damping}, {"mass", &set.mass}, {"gains", &set.gains}, {"controllers", &set.controllers}};
  for (const auto& [key, field] : lists)
    if (o.value(key, json()).is_string()) *field = o[key].get<std::string>();
  if (o.value("duration", json()).is_number()) set.duration = o["duration"].get<double>();
  return set;
}

json DoorSweepConfiguration(const DoorStudyConfig& c, const json& options) {
  // What the sweep's metrics say of its settings (DoorSweepMetrics without the cells), plus the hand.
  DoorSweepResult empty;
  empty.sweep = c.sweep;
  json settings = DoorSweepMetrics(c, empty);
  settings.erase("wall_seconds");
  settings.erase("file");  // where it resolved on this host; its bytes are hashed
  settings["hand_config"] = {{"stiffness", c.hand.stiffness}, {"damping", c.hand.damping}, {"mass", c.hand.mass},
                             {"waypoints", c.hand.waypoints.size()}, {"duration", c.duration}};
  return Configuration("door-sweep", options, settings, {c.file}, DoorSweepJobNames(c));
}

int DoorSweep(const std::string& file, const std::string& out, const DoorSweepOverrides& set, const JobArgs& jobs = {}) {
  const DoorStudyConfig c = ResolveDoorSweep(file, set);
  const Parallel parallel = jobs.Resolve();
  Progress progress("door-sweep");
  const DoorSweepResult r = RunDoorSweep(c, progress.Steps(), parallel);
  progress.Finish();
  if (!parallel.shard.whole()) {
    std::vector<json> results;
    for (const DoorSweepCell& cell : r.cells) results.push_back(DoorSweepCellJson(cell));
    const json options = DoorSweepOptionsJson(file, set);
    const std::vector<std::string> names = DoorSweepJobNames(c);
    WriteShard(out, "door-sweep", options, DoorSweepConfiguration(c, options), parallel, static_cast<int>(names.size()), names,
               results, r.wall_seconds);
    return 0;
  }
  const std::string note = WriteDoorSweepReport(out, c, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("door sweep: %zu grid points x controllers, %d runs in %.1f s; wrote %s/report.md\n", r.cells.size(), r.runs,
              r.wall_seconds, out.c_str());
  return 0;
}

int MergeDoorSweep(const std::vector<ShardManifest>& shards, const std::string& out) {
  const json& o = shards.front().options;
  const DoorStudyConfig c = ResolveDoorSweep(o.value("scenario", ""), DoorSweepOverridesFromJson(o));
  CheckShardsMatch(shards, DoorSweepConfiguration(c, o));
  DoorSweepResult r;
  r.sweep = c.sweep;
  const std::vector<json> results = MergedResults(shards);
  for (size_t i = 0; i < results.size(); ++i) {
    r.cells.push_back(DoorSweepCellFromJson(results[i], "shard job " + std::to_string(i)));
    r.runs += static_cast<int>(r.cells.back().runs.size());
  }
  r.wall_seconds = LongestShard(shards);
  const std::string note = WriteDoorSweepReport(out, c, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("merged %zu shards of door-sweep (%zu cells, %d runs); wrote %s/report.md\n", shards.size(), r.cells.size(), r.runs,
              out.c_str());
  return 0;
}

int MergeDelaySweep(const std::vector<ShardManifest>& shards, const std::string& out);

int Merge(const std::vector<std::string>& dirs, const std::string& out) {
  const std::vector<ShardManifest> shards = ReadShards(dirs);
  const std::string& command = shards.front().command;
  if (command == "evaluate") return MergeEvaluate(shards, out);
  if (command == "sweep") return MergeSweep(shards, out);
  if (command == "door-sweep") return MergeDoorSweep(shards, out);
  if (command == "delay-sweep") return MergeDelaySweep(shards, out);
  std::string supported;
  for (const auto& c : kShardedCommands) supported += (supported.empty() ? "" : ", ") + c;
  throw ConfigError("merge: " + shards.front().dir + " is a shard of `s4c " + command + "`, which merge does not combine (it combines " +
                    supported + ")");
}

// What `s4c delay-sweep` reads as text: the lists and the passivity settings.
struct DelaySweepArgs {
  DelaySweepOptions options;
  std::string delays = "0,10,20,50,100,150,200", controllers = "2c-GC,2c-DC,4c-GC,4c-DC,2c-GC-FF,2c-GC-LFB",
              passivity = "off,on", out = "results/delay_sweep";
};

DelaySweepOptions ResolveDelaySweep(DelaySweepArgs a) {
  DelaySweepOptions& o = a.options;
  o.delays_ms = ParseNumbers(a.delays, "--delays", limits::kMaxSweepValues);
  o.controllers = SplitList(a.controllers);
  o.passivity.clear();
  for (const std::string& word : SplitList(a.passivity)) {
    if (word != "off" && word != "on") throw ConfigError("--passivity: expected off, on or off,on, found '" + word + "'");
    o.passivity.push_back(word == "on");
  }
  return o;
}

json DelaySweepOptionsJson(const DelaySweepArgs& a) {
  const DelaySweepOptions& o = a.options;
  return {{"free", o.free_scenario}, {"contact", o.contact_scenario}, {"door_scenario", o.door_scenario},
          {"delays", a.delays},      {"jitter", o.jitter_ms},          {"loss", o.loss},
          {"controllers", a.controllers}, {"passivity", a.passivity},  {"trials", o.trials},
          {"magnitude", o.magnitude}, {"duration", o.duration},        {"door", o.door},
          {"door_duration", o.door_duration}, {"logs", o.logs}};
}

DelaySweepArgs DelaySweepArgsFromJson(const json& j) {
  DelaySweepArgs a;
  DelaySweepOptions& o = a.options;
  o.free_scenario = j.value("free", o.free_scenario);
  o.contact_scenario = j.value("contact", o.contact_scenario);
  o.door_scenario = j.value("door_scenario", o.door_scenario);
  a.delays = j.value("delays", a.delays);
  o.jitter_ms = j.value("jitter", o.jitter_ms);
  o.loss = j.value("loss", o.loss);
  a.controllers = j.value("controllers", a.controllers);
  a.passivity = j.value("passivity", a.passivity);
  o.trials = j.value("trials", o.trials);
  o.magnitude = j.value("magnitude", o.magnitude);
  o.duration = j.value("duration", o.duration);
  o.door = j.value("door", o.door);
  o.door_duration = j.value("door_duration", o.door_duration);
  o.logs = j.value("logs", o.logs);
  return a;
}

json DelaySweepConfiguration(const DelaySweepResult& planned, const json& options) {
  json settings = DelaySweepMetrics(planned);
  settings.erase("wall_seconds");
  std::vector<std::string> files;
  for (auto& e : settings["experiments"]) {
    files.push_back(e.value("file", ""));
    e.erase("file");  // where it resolved on this host; its bytes are hashed
  }
  return Configuration("delay-sweep", options, settings, files, DelaySweepJobNames(planned));
}

int DelaySweep(DelaySweepArgs a, const JobArgs& jobs = {}) {
  const DelaySweepOptions o = ResolveDelaySweep(a);
  // RunDelaySweep checks every option against the files before the first run.
  const Parallel parallel = jobs.Resolve();
  Progress progress("delay-sweep");
  const DelaySweepResult r = RunDelaySweep(o, a.out, progress.Steps(), parallel);
  progress.Finish();
  if (!parallel.shard.whole()) {
    const json runs = DelaySweepMetrics(r)["runs"];
    const std::vector<json> results(runs.begin(), runs.end());
    const json options = DelaySweepOptionsJson(a);
    const std::vector<std::string> names = DelaySweepJobNames(r);
    WriteShard(a.out, "delay-sweep", options, DelaySweepConfiguration(PlanDelaySweep(o), options), parallel,
               static_cast<int>(names.size()), names, results, r.wall_seconds);
    return 0;
  }
  const std::string note = WriteDelaySweepReport(a.out, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  int unstable[2] = {0, 0}, runs[2] = {0, 0};
  for (const DelayRun& run : r.runs) ++runs[run.point.passivity], unstable[run.point.passivity] += !run.stable;
  std::printf("delay sweep: %zu runs in %.1f s; unstable with the passivity controller off %d of %d, on %d of %d; wrote %s/report.md\n",
              r.runs.size(), r.wall_seconds, unstable[0], runs[0], unstable[1], runs[1], a.out.c_str());
  return 0;
}

// The shards' runs are the entries of metrics.json's "runs" as each shard computed them; the
// rest of metrics.json comes from the plan, so the report stage sees what an unsharded run has.
int MergeDelaySweep(const std::vector<ShardManifest>& shards, const std::string& out) {
  const DelaySweepArgs a = DelaySweepArgsFromJson(shards.front().options);
  const DelaySweepResult planned = PlanDelaySweep(ResolveDelaySweep(a));
  CheckShardsMatch(shards, DelaySweepConfiguration(planned, shards.front().options));
  json metrics = DelaySweepMetrics(planned);
  metrics["wall_seconds"] = LongestShard(shards);
  metrics["runs"] = MergedResults(shards);
  CopyShardFiles(shards, "trials", out);
  const std::string note = WriteDelaySweepReport(out, metrics);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("merged %zu shards of delay-sweep (%zu runs); wrote %s/report.md\n", shards.size(), metrics["runs"].size(),
              out.c_str());
  return 0;
}

int Stability(const StabilityOptions& options, const std::string& out) {
  Progress progress("stability");
  const std::string report = RunStabilityStudy(options, out, [&](double f, const std::string& l) { progress.Update(f, l); });
  progress.Finish();
  std::printf("%s\nwrote %s/report.md\n", report.c_str(), out.c_str());
  return 0;
}

// --- scenes ---------------------------------------------------------------------------------

struct SceneArgs {
  std::string scene = "scenes/teleop.yaml";
  std::string camera = "overview";
  int width = 640, height = 480;
  void Add(CLI::App* cmd) {
    cmd->add_option("--scene", scene, "scene file (relative paths also looked up in models/)")
        ->capture_default_str();
    cmd->add_option("--camera", camera, "camera of the scene MJCF to render from")->capture_default_str();
    cmd->add_option("--width", width, "image width [px]")->capture_default_str()->check(CLI::Range(16, limits::kMaxRenderWidth));
    cmd->add_option("--height", height, "image height [px]")->capture_default_str()->check(CLI::Range(16, limits::kMaxRenderHeight));
  }
};

void SetPose(sim::SceneConfig* scene, const std::string& arm, const std::string& text) {
  if (text.empty()) return;
  for (auto& a : scene->arms)
    if (a.name == arm) {
      JointVector q = ParseVector(text, "--q-" + arm);
      if (q.size() != a.q_initial.size())
        throw ConfigError("--q-" + arm + ": expected " + std::to_string(a.q_initial.size()) +
                          " values, found " + std::to_string(q.size()));
      a.q_initial = q;
      return;
    }
  throw ConfigError("--q-" + arm + ": the scene has no arm '" + arm + "'");
}

int Render(const SceneArgs& args, const std::string& out, const std::string& q_leader,
           const std::string& q_follower) {
  sim::SceneConfig scene = LoadScene(ModelPath(args.scene));
  SetPose(&scene, "leader", q_leader);
  SetPose(&scene, "follower", q_follower);
  sim::World world(scene);
  sim::OffscreenRenderer renderer(world.model(), args.width, args.height);
  sim::WritePng(out, renderer.Render(world.data(), args.camera));
  std::printf("wrote %s (%dx%d, camera '%s')\n", out.c_str(), args.width, args.height, args.camera.c_str());
  return 0;
}

int Run(const SceneArgs& args, double duration, const std::string& out_dir) {
  if (!(duration > 0 && duration <= limits::kMaxSimulatedSeconds))
    throw ConfigError("--duration: " + AsTyped("expected > 0 and <= " + FormatNumber(limits::kMaxSimulatedSeconds) +
                                                   " s (24 h), found " + FormatNumber(duration),
                                               "--duration"));
  const std::string scene_path = ModelPath(args.scene);
  sim::World world(LoadScene(scene_path));
  fs::create_directories(out_dir);
  sim::OffscreenRenderer renderer(world.model(), args.width, args.height);
  sim::WritePng((fs::path(out_dir) / "start.png").string(), renderer.Render(world.data(), args.camera));

  const size_t cycles = static_cast<size_t>(std::lround(duration / world.control_period())) + 1;
  std::vector<HoldLog> logs;
  for (int i = 0; i < world.arm_count(); ++i) logs.emplace_back(world.arm(i).dof(), cycles);
  std::fprintf(stderr, "s4c run: %s, %d arms holding their home pose for %.1f s\n", scene_path.c_str(),
               world.arm_count(), duration);
  Progress progress("run");
  const HoldRunResult result = RunHold(world, duration, &logs, [&](double f) {
    progress.Update(f, "t = " + Num(world.time(), 1, 'f') + " s");
  });
  progress.Finish();
  sim::WritePng((fs::path(out_dir) / "end.png").string(), renderer.Render(world.data(), args.camera));

  json metrics;
  metrics["scene"] = scene_path;
  metrics["duration_s"] = result.simulated_seconds;
  metrics["wall_s"] = result.wall_seconds;
  metrics["real_time_factor"] = result.simulated_seconds / result.wall_seconds;
  metrics["control_period_s"] = world.control_period();
  metrics["substeps"] = world.substeps();
  metrics["faults"] = result.faults;
  if (!result.first_fault.empty()) metrics["fault_description"] = result.first_fault;
  metrics["mujoco_warnings"] = result.warnings;
  std::string table;
  bool all_ok = true;
  for (int i = 0; i < world.arm_count(); ++i) {
    const auto& name = world.arm(i).name();
    const std::string csv = (fs::path(out_dir) / (name + ".csv")).string();
    WriteCsv(logs[i].log(), csv);
    metrics["arms"][name]["max_hold_error_rad"] = JsonArray(result.max_error[i]);
    metrics["arms"][name]["log"] = name + ".csv";
    // Keyed by arm name, as SaturationJson keys its leader and follower, so SaturatedJoints reads it.
    const SaturationTime& sat = result.saturation[i];
    metrics["saturation"][name] = {{"fraction", JsonArray(sat.fraction)}, {"seconds", JsonArray(sat.seconds)}};
    const bool ok = result.max_error[i].maxCoeff() < 1e-3;
    all_ok = all_ok && ok;
    table += "| " + name + " | " + Nums(result.max_error[i] * 1e3, 3, 'f') + " | " + Nums(sat.seconds, 4) + " | " +
             (ok ? "yes" : "**no**") + " |\n";
  }
  std::string saturated;  // every arm's joints above the reporting fraction, in joint order
  for (int i = 0; i < world.arm_count(); ++i) {
    const SaturationTime& sat = result.saturation[i];
    for (Eigen::Index j = 0; j < sat.fraction.size(); ++j)
      if (sat.fraction(j) > kSaturationReportFraction)
        saturated += (saturated.empty() ? "" : ", ") + world.arm(i).name() + " J" + std::to_string(j + 1) + " " +
                     Num(100 * sat.fraction(j), 3) + " % (" + Num(sat.seconds(j), 3) + " s)";
  }
  WriteFileAtomically((fs::path(out_dir) / "metrics.json").string(), metrics.dump(2) + "\n");
  std::ostringstream report;
  report << "# Lockstep hold run\n\n"
         << "Both arms of `" << scene_path << "` hold their home pose for " << result.simulated_seconds
         << " s with joint PID (the paper's Table II gains) plus gravity compensation from the nominal "
            "URDF model, on the simulated plant (armature, Coulomb and viscous friction with stiction, "
            "encoder and torque quantization, torque noise).\n\n"
         << "| arm | max hold error per joint [mrad] | torque saturated per joint [s] | within 1 mrad |\n|---|---|---|---|\n"
         << table << "\n"
         << (saturated.empty() ? "No joint's torque was at the supervisor's limit for more than " + Num(100 * kSaturationReportFraction) + " % of the run.\n\n"
                               : "Torque at the supervisor's limit for more than " + Num(100 * kSaturationReportFraction) +
                                     " % of the run: " + saturated + ".\n\n")
         << "Simulated " << result.simulated_seconds << " s in " << Num(result.wall_seconds, 3, 'f')
         << " s wall (" << Num(result.simulated_seconds / result.wall_seconds, 0, 'f')
         << "x real time), " << world.substeps() << " physics substeps per 2 ms control period, "
         << result.faults << " faulted cycles, " << result.warnings << " MuJoCo warnings.\n\n"
         << (result.first_fault.empty() ? std::string()
                                        : "First fault (the safety supervisor of the arm sides): " + result.first_fault + "\n\n")
         << "![start](start.png) ![end](end.png)\n\n"
         << "Logs: one CSV per arm, columns:\n\n" << DescribeChannels(logs[0].log()) << "\n";
  WriteFileAtomically((fs::path(out_dir) / "report.md").string(), report.str());
  std::printf("wrote %s (report.md, metrics.json, %d CSV logs, start.png, end.png)\n", out_dir.c_str(),
              world.arm_count());
  std::printf("max hold error: ");
  for (int i = 0; i < world.arm_count(); ++i)
    std::printf("%s %.3g mrad  ", world.arm(i).name().c_str(), 1e3 * result.max_error[i].maxCoeff());
  std::printf("\n");
  if (!result.first_fault.empty())
    std::fprintf(stderr, "s4c run: %d faulted cycles; first fault: %s\n", result.faults, result.first_fault.c_str());
  return all_ok && result.faults == 0 ? 0 : 1;
}

int Replay(const ReplayOptions& options, const std::string& out) {
  Progress progress("replay");
  const ReplayResult r = RunReplay(options, [&](double f, const std::string& label) { progress.Update(f, label); });
  progress.Finish();
  for (const auto& n : r.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  const std::string note = WriteReplayReport(out, r);
  if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
  std::printf("replayed %s (%d rows, %s s) with %s in %.1f s; wrote %s/report.md, metrics.json, replay.csv\n",
              r.log.dir.c_str(), r.log.rows(), Num(r.log.rows() / r.log.config.rate, 4).c_str(), r.controller.c_str(),
              r.wall_seconds, out.c_str());
  std::printf("follower q error, free motion (%d rows), RMS per joint [mrad]: %s; max: %s\n", r.free.rows,
              Nums(1e3 * r.free.q_rms).c_str(), Nums(1e3 * r.free.q_max).c_str());
  if (r.contact.rows > 0)
    std::printf("contact segments (%d rows, flagged), RMS per joint [mrad]: %s\n", r.contact.rows,
                Nums(1e3 * r.contact.q_rms).c_str());
  return r.faults == 0 ? 0 : 1;
}

// CLI11 says only "A subcommand is required" when the word after `s4c` (or `s4c model`) is not
// one of its commands: name the word, the near miss and the commands. Other parse errors as CLI11
// prints them.
int ParseFailure(CLI::App& app, const CLI::ParseError& e) {
  CLI::App* at = &app;
  while (!at->get_subcommands().empty()) at = at->get_subcommands().front();
  if (!dynamic_cast<const CLI::RequiredError*>(&e) || at->get_require_subcommand_min() == 0) return app.exit(e);
  std::vector<std::string> names;
  for (const CLI::App* c : at->get_subcommands([](CLI::App*) { return true; })) names.push_back(c->get_name());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string command = at == &app ? "s4c" : "s4c " + at->get_name();
  std::vector<std::string> words = at->remaining();
  if (words.empty()) {
    std::fprintf(stderr, "%s: a command is required: %s (%s --help describes them)\n", command.c_str(), list.c_str(),
                 command.c_str());
  } else {
    const std::string guess = yaml::NearMiss(words.front(), names);
    std::fprintf(stderr, "%s: '%s' is not a command%s; the commands are %s (%s --help describes them)\n",
                 command.c_str(), words.front().c_str(), guess.empty() ? "" : (" (did you mean " + guess + "?)").c_str(),
                 list.c_str(), command.c_str());
  }
  return e.get_exit_code();
}

// `s4c view ARGS`: runs s4c-view ARGS, the viewer program next to this one. It is a program of
// its own because its window draws through GLX (libGL) and this one renders through OSMesa,
// which must not share a process (viewer/live_viewer.h). Returns only on failure.
int ExecViewer(int argc, char** argv) {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  const fs::path viewer = (error ? fs::path(argv[0]) : self).parent_path() / "s4c-view";
  if (!fs::exists(viewer)) {
    std::fprintf(stderr,
                 "s4c view: the viewer program %s is not installed; it is built when CMake finds GLFW 3 (Debian: "
                 "apt-get install libglfw3-dev, then build again; docs/viewer.md)\n",
                 viewer.c_str());
    return 2;
  }
  std::vector<char*> args{const_cast<char*>(viewer.c_str())};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(viewer.c_str(), args.data());
  std::fprintf(stderr, "s4c view: cannot run %s: %s\n", viewer.c_str(), std::strerror(errno));
  return 2;
}

}  // namespace
}  // namespace s4c::scenarios

int main(int argc, char** argv) {
  using namespace s4c::scenarios;
  if (argc >= 2 && std::string(argv[1]) == "view") return ExecViewer(argc, argv);
  CLI::App app{"s4c: sensorless four-channel bilateral teleoperation testbed (Barrett WAMs, MuJoCo)"};
  app.require_subcommand(1);
  app.footer(DataLookupNote());

  CLI::App* model = app.add_subcommand("model", "inspect a robot model (URDF or arm file)");
  model->require_subcommand(1);
  ModelArgs info_args, id_args, mjcf_args;
  bool info_json = false, id_json = false;
  CLI::App* info = model->add_subcommand("info", "joints, limits, masses, controlled and locked joints");
  info_args.Add(info);
  info->add_flag("--json", info_json, "print JSON");
  CLI::App* id = model->add_subcommand("id", "inverse-dynamics torques tau(q, dq, ddq) of eq. 12");
  id_args.Add(id);
  std::string q, dq, ddq;
  id->add_option("--q", q, "joint positions [rad], comma-separated")->required();
  id->add_option("--dq", dq, "joint velocities [rad/s] (default 0)");
  id->add_option("--ddq", ddq, "joint accelerations [rad/s^2] (default 0)");
  id->add_flag("--json", id_json, "print JSON");
  CLI::App* mjcf = model->add_subcommand("mjcf", "print a loadable MJCF model of the arm, as the simulator generates it from the URDF");
  mjcf_args.Add(mjcf);
  std::string prefix;
  mjcf->add_option("--prefix", prefix, "name prefix, e.g. leader/");
  bool mjcf_fragment = false;
  mjcf->add_flag("--fragment", mjcf_fragment,
                 "print only the arm's bodies, as a scene includes them (<include file=...> inside a body)");

  CLI::App* base_params = model->add_subcommand("base-params", "count and names of the base parameters (Gautier's numerical method)");
  ModelArgs base_args;
  base_args.Add(base_params);
  std::string terms = "viscous";
  bool base_json = false;
  base_params->add_option("--friction", terms, "drive terms: viscous[,coulomb][,offset][,armature]")->capture_default_str();
  base_params->add_flag("--json", base_json, "print JSON");

  SceneArgs render_args, run_args;
  CLI::App* render = app.add_subcommand("render", "render the scene off-screen (OSMesa) to a PNG");
  render_args.Add(render);
  std::string render_out = "scene.png", q_leader, q_follower;
  render->add_option("--out", render_out, "PNG file to write")->capture_default_str();
  render->add_option("--q-leader", q_leader, "leader joint positions [rad] (default: home)");
  render->add_option("--q-follower", q_follower, "follower joint positions [rad] (default: home)");

  CLI::App* run = app.add_subcommand(
      "run", "smoke run: both arms holding home in lockstep; writes logs, metrics, renders, report");
  run_args.Add(run);
  double duration = 10.0;
  std::string run_out = "results/run";
  run->add_option("--duration", duration, "simulated seconds")->capture_default_str();
  run->add_option("--out", run_out, "output folder")->capture_default_str();

  CLI::App* identify = app.add_subcommand(
      "identify", "excite, log, estimate (OLS + feasible) and validate an arm's inverse dynamics in the sim");
  IdentifyArgs ia;
  IdentificationConfig& ic = ia.config;
  identify->add_option("--scene", ic.scene, "scene file")->capture_default_str();
  identify->add_option("--arm", ia.arms, "leader, follower or both")->check(CLI::IsMember({"leader", "follower", "both"}))->capture_default_str();
  identify->add_option("--friction", ia.terms, "model terms: viscous[,coulomb][,offset][,armature]")->capture_default_str();
  identify->add_option("--duration", ic.duration, "excitation length [s]")->capture_default_str();
  identify->add_option("--validation", ic.validation_trajectories, "number of random validation trajectories")->capture_default_str();
  identify->add_option("--validation-duration", ic.validation_duration, "length of each [s]")->capture_default_str();
  identify->add_option("--max-evaluations", ic.excitation.max_evaluations, "excitation optimizer budget")->capture_default_str();
  identify->add_option("--max-seconds", ic.excitation.max_seconds, "excitation optimizer time budget [s]")->capture_default_str();
  identify->add_option("--source", ic.processing.source, "measured (as a WAM logs) or truth (the sim's exact signals)")
      ->check(CLI::IsMember({"measured", "truth"}))->capture_default_str();
  identify->add_flag("--ideal-plant", ic.ideal_plant, "rigid body + viscous friction only (no armature, dry friction, quantization, noise)");
  identify->add_flag_callback("--no-feasible", [&ic] { ic.feasible = false; }, "skip the physically feasible estimate");
  identify->add_option("--seed", ic.seed, "seed of the plant noise and the trajectories")->capture_default_str();
  identify->add_option("--out", ia.out, "report folder")->capture_default_str();
  identify->add_option("--params-dir", ia.params_dir, "where to write <arm>.yaml (default: models/ident)");

  CLI::App* evaluate = app.add_subcommand("evaluate", "every controller on every trial of the scenario files: metrics, report, bar charts");
  std::vector<std::string> eval_files = kEvaluationFiles;
  std::string eval_out = "results/evaluate";
  EvaluateOverrides eval_set;
  evaluate->add_option("scenarios", eval_files, "scenario files (default: free motion and hard contact at the paper's Cf = 0.5, the group's protocols and the project's)");
  evaluate->add_option("--out", eval_out, "results folder")->capture_default_str();
  evaluate->add_option("--trials", eval_set.trials, "trials per magnitude (default: each file's `trials`)");
  evaluate->add_option("--duration", eval_set.duration, "trial length [s] (default: each file's `duration`)");
  evaluate->add_option("--controllers", eval_set.controllers, "comma-separated subset, e.g. 2c-GC,4c-DC (default: each file's)");
  evaluate->add_option("--implementation", eval_set.implementation,
                       "paper (the paper's text) or group (the group's code: ff at the own state, estimate from the last "
                       "output, unfiltered, libbarrett-style gravity, logged kd); default: each file's")
      ->check(CLI::IsMember({"paper", "group"}));
  JobArgs eval_jobs, sweep_jobs, door_jobs, door_sweep_jobs, delay_sweep_jobs;
  eval_jobs.Add(evaluate, true);
  std::string eval_group_logs;
  evaluate->add_option("--group-logs", eval_group_logs,
                       "also write each trial's leader side in the paper's group's log layout, one folder per trial "
                       "under this folder (for s4c replay)");

  CLI::App* sweep = app.add_subcommand("sweep", "sweep Cf or alpha on a scenario: where stability and passivity end");
  std::string sweep_file = kSweepFile, sweep_param = "cf", sweep_controller = "4c-DC",
              sweep_out = "results/sweep", sweep_values = "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0";
  int sweep_magnitude = 0;
  sweep->add_option("--scenario", sweep_file, "scenario file")->capture_default_str();
  sweep->add_option("--parameter", sweep_param, "cf (force gain) or alpha (acceleration scale)")
      ->check(CLI::IsMember({"cf", "alpha"}))->capture_default_str();
  sweep->add_option("--values", sweep_values, "comma-separated values")->capture_default_str();
  sweep->add_option("--controller", sweep_controller, "architecture")->capture_default_str();
  sweep->add_option("--magnitude", sweep_magnitude, "magnitude index of the scenario")->capture_default_str();
  sweep->add_option("--out", sweep_out, "results folder")->capture_default_str();
  sweep_jobs.Add(sweep, true);

  CLI::App* door = app.add_subcommand("door", "the door-opening case study: every controller, scored, plotted and rendered");
  std::string door_file = kDoorFile, door_out = "results/door";
  DoorOverrides door_set;
  bool door_no_render = false;
  door->add_option("--scenario", door_file, "door scenario file")->capture_default_str();
  door->add_option("--out", door_out, "results folder")->capture_default_str();
  door->add_option("--controllers", door_set.controllers, "comma-separated subset, e.g. 2c-GC,4c-DC (default: the file's)");
  door->add_option("--duration", door_set.duration, "run length [s] (default: the file's)");
  door->add_option("--camera", door_set.camera, "the one camera of the video and every key frame (default: the file's render block)");
  door->add_flag("--no-render", door_no_render, "no key frames or videos");
  door_jobs.Add(door, false);

  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "main job: identification, transparency evaluation and door study, figures, renders, one report");
  ReproduceOptions repro;
  bool repro_no_render = false;
  reproduce->add_option("--out", repro.out, "results folder")->capture_default_str();
  reproduce->add_option("--only", repro.only, "comma-separated parts: identify, evaluate, door, sweep")->capture_default_str();
  reproduce->add_flag("--reidentify", repro.reidentify, "identify again even if <out>/identify/params holds parameters");
  reproduce->add_flag("--no-render", repro_no_render, "no key frames or videos");
  int repro_workers = 0;
  reproduce->add_option("-j,--jobs", repro_workers, "trials run side by side in each part (0: every core)")->capture_default_str();

  CLI::App* replay = app.add_subcommand(
      "replay", "play a logged bilateral run's leader (the paper's group's log layout) to the simulated follower; compare");
  ReplayOptions ro;
  std::string replay_out = "results/replay";
  replay->add_option("log", ro.log_dir, "log folder: config.txt, kinematics.txt, dynamics.txt (docs/replay.md)")->required();
  replay->add_option("--controller", ro.controller, "architecture or u<N> (default: config.txt's, else the folder's u<N>)");
  replay->add_option("--scenario", ro.scenario, "scenario file: scene, controller settings, link")->capture_default_str();
  replay->add_option("--out", replay_out, "results folder")->capture_default_str();
  replay->add_option("--contact-threshold", ro.contact_threshold,
                     "[N m] excess of the logged follower estimate over the simulated one above which a row is loaded")->capture_default_str();
  replay->add_option("--contact-min-time", ro.contact_min_time, "[s] shortest loaded run that is a contact")->capture_default_str();
  replay->add_option("--contact-margin", ro.contact_margin, "[s] added before and after each contact")->capture_default_str();
  CLI::App* door_sweep = app.add_subcommand(
      "door-sweep", "the door task over a grid of operator hands (K, D, m): each controller's stability margin");
  std::string door_sweep_file = kDoorFile, door_sweep_out = "results/door_sweep";
  DoorSweepOverrides door_sweep_set;
  door_sweep->add_option("--scenario", door_sweep_file, "door scenario file (its sweep: block is the grid)")->capture_default_str();
  door_sweep->add_option("--out", door_sweep_out, "results folder")->capture_default_str();
  door_sweep->add_flag("--quick", door_sweep_set.quick, "2 x 2 x 2 grid, gains 0, 0.5, 1, 2c-GC and 4c-DC, 3 s runs (a smoke test)");
  door_sweep->add_option("--stiffness", door_sweep_set.stiffness, "K values [N/m], comma-separated (default: the file's)");
  door_sweep->add_option("--damping", door_sweep_set.damping, "D values [N s/m] (default: the file's)");
  door_sweep->add_option("--mass", door_sweep_set.mass, "hand masses [kg] (default: the file's)");
  door_sweep->add_option("--gains", door_sweep_set.gains, "force-feedback gains searched, 0..1 (default: the file's)");
  door_sweep->add_option("--controllers", door_sweep_set.controllers, "comma-separated (default: the file's sweep: list)");
  door_sweep->add_option("--duration", door_sweep_set.duration, "run length [s] (default: the file's)");
  door_sweep_jobs.Add(door_sweep, true);
  CLI::App* delay_sweep = app.add_subcommand(
      "delay-sweep",
      "the controllers under link delay, jitter and loss, passivity controller off and on: stability, channel energy, "
      "transparency; report and figures");
  DelaySweepArgs ds;
  delay_sweep->add_option("--free", ds.options.free_scenario, "free-motion scenario file")->capture_default_str();
  delay_sweep->add_option("--contact", ds.options.contact_scenario, "hard-contact scenario file")->capture_default_str();
  delay_sweep->add_option("--delays", ds.delays,
                          "one-way delays [ms], comma-separated, multiples of the 2 ms cycle (0: the in-process link's "
                          "floor of one cycle, 2 ms)")->capture_default_str();
  delay_sweep->add_option("--jitter", ds.options.jitter_ms, "extra delay [ms], uniform 0..jitter, a multiple of 2 ms")
      ->capture_default_str();
  delay_sweep->add_option("--loss", ds.options.loss, "probability that a message is lost, 0 <= loss < 1")->capture_default_str();
  delay_sweep->add_option("--controllers", ds.controllers, "comma-separated architectures")->capture_default_str();
  delay_sweep->add_option("--passivity", ds.passivity, "passivity controller: off, on, or off,on")->capture_default_str();
  delay_sweep->add_option("--trials", ds.options.trials, "trials per point (trial 0, 1, ...)")->capture_default_str();
  delay_sweep->add_option("--magnitude", ds.options.magnitude, "magnitude index of both scenario files")->capture_default_str();
  delay_sweep->add_option("--duration", ds.options.duration, "trial length [s] (0: each file's)")->capture_default_str();
  delay_sweep->add_flag("--door", ds.options.door, "also the door study at 0, 20 and 50 ms, passivity controller off and on");
  delay_sweep->add_option("--door-scenario", ds.options.door_scenario, "door scenario file")->capture_default_str();
  delay_sweep->add_option("--door-duration", ds.options.door_duration, "door run length [s] (0: the file's)")->capture_default_str();
  delay_sweep->add_flag("--logs", ds.options.logs, "also write every trial's log (CSV) under <out>/trials/");
  delay_sweep->add_option("--out", ds.out, "results folder")->capture_default_str();
  delay_sweep_jobs.Add(delay_sweep, true);
  delay_sweep->footer(
      "Every run raises both sides' link_policy.max_delay to 1 s, so that the sides run the law at any delay instead "
      "of holding. Writes metrics.json, delay_sweep.csv, report.md and delay_sweep_<experiment>.png (docs/delay.md).");
  CLI::App* merge = app.add_subcommand(
      "merge", "combine the shard folders of one `--shard K/N` run (evaluate, sweep, door-sweep, delay-sweep) into its results");
  std::string merge_out;
  std::vector<std::string> merge_dirs;
  merge->add_option("--out", merge_out, "results folder, as the unsharded run's --out")->required();
  merge->add_option("shards", merge_dirs, "the --out folders of shards 1/N .. N/N, any order")->required();
  merge->footer("Writes what the unsharded run writes (metrics.json, CSVs, report.md, plots); wall-time fields are the longest "
                "shard's. docs/parallel.md.");
  CLI::App* stability = app.add_subcommand(
      "stability", "linear model of the bilateral loop: poles, Cf boundary, mechanism, checked against the sim; tracking-error spectra");
  StabilityOptions stab;
  std::string stab_out = "results/stability", stab_controllers = "4c-GC,4c-DC";
  bool stab_no_sim = false, stab_no_spectra = false;
  stability->add_option("--scenario", stab.free_scenario, "free-motion scenario file")->capture_default_str();
  stability->add_option("--contact-scenario", stab.contact_scenario, "hard-contact scenario file")->capture_default_str();
  stability->add_option("--controllers", stab_controllers, "architectures of the pole study")->capture_default_str();
  stability->add_option("--sim-boundary", stab.sim_boundary_steps, "bisection steps of the sim's Cf boundary per case (0: skip)")
      ->capture_default_str()->check(CLI::Range(0, 12));
  stability->add_option("--sim-boundary-duration", stab.sim_boundary_duration, "[s] per bisection trial")
      ->capture_default_str()->check(CLI::Range(0.5, 60.0));
  stability->add_option("--low-pass", stab.estimate_low_pass, "[rad/s] the estimate's low-pass when on")
      ->capture_default_str()->check(CLI::Range(1.0, 1e4));
  stability->add_flag("--no-sim", stab_no_sim, "the linear model only");
  stability->add_flag("--no-spectra", stab_no_spectra, "no free-motion spectra");
  stability->add_option("--out", stab_out, "results folder")->capture_default_str();

  CLI::App* soak = app.add_subcommand(
      "soak", "long randomized operator run (free motion, door): energy bound, faults, memory, MuJoCo warnings; soak.md, soak.json");
  SoakOptions soak_o;
  std::string soak_controllers, soak_parts, soak_out = "results/soak";
  bool soak_fixed_hand = false;
  soak->add_option("--duration", soak_o.duration, "simulated seconds per part and controller")->capture_default_str();
  soak->add_option("--controllers", soak_controllers, "comma-separated (default: 2c-GC,4c-DC)");
  soak->add_option("--parts", soak_parts, "comma-separated: free_motion, door (default: both)");
  // Checked on the text: a negative number would wrap around in the unsigned seed.
  soak->add_option("--seed", soak_o.seed, "of the operator's noise, the hands and the scenes")
      ->check(CLI::Range(0.0, 1e18))->capture_default_str();
  soak->add_option("--free-scenario", soak_o.free_scenario, "free-motion scenario file")->capture_default_str();
  soak->add_option("--door-scenario", soak_o.door_scenario, "door scenario file")->capture_default_str();
  soak->add_option("--door-hold", soak_o.door_hold, "[s] longest random hold of the last waypoint per door episode")->capture_default_str();
  soak->add_flag("--fixed-hand", soak_fixed_hand, "door: the file's hand and exactly --door-hold of hold every episode");
  soak->add_option("--energy-bound", soak_o.energy_bound, "[J] most energy the two-port may give out")->capture_default_str();
  soak->add_option("--report-every", soak_o.report_every, "[simulated s] between progress lines and memory samples")->capture_default_str();
  soak->add_option("--out", soak_out, "results folder")->capture_default_str();

  // Listed for --help only: main runs the viewer program before parsing (ExecViewer).
  app.add_subcommand("view", "run a scenario live in a window (s4c-view; `s4c view --help`, docs/viewer.md)")
      ->prefix_command();

  s4c::hw::CheckNumericFlags(app);
  s4c::hw::RefuseEmptyPaths(app);
  g_argv.assign(argv, argv + argc);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ParseFailure(app, e);
  }
  try {
    if (info->parsed()) return ModelInfo(info_args, info_json);
    if (id->parsed()) return ModelId(id_args, q, dq, ddq, id_json);
    if (mjcf->parsed()) return ModelMjcf(mjcf_args, prefix, mjcf_fragment);
    if (base_params->parsed()) return BaseParams(base_args, terms, base_json);
    if (identify->parsed()) return Identify(ic.scene, ia);
    if (reproduce->parsed()) {
      repro.render = !repro_no_render;
      repro.workers = ResolveWorkers(repro_workers);
      return Reproduce(repro);
    }
    if (door_sweep->parsed()) return DoorSweep(door_sweep_file, door_sweep_out, door_sweep_set, door_sweep_jobs);
    if (door->parsed()) return Door(door_file, door_out, door_set, !door_no_render, "", door_jobs);
    if (merge->parsed()) return Merge(merge_dirs, merge_out);
    if (stability->parsed()) {
      stab.controllers = SplitList(stab_controllers);
      stab.simulate = !stab_no_sim;
      stab.spectra = !stab_no_spectra;
      return Stability(stab, stab_out);
    }
    if (delay_sweep->parsed()) return DelaySweep(ds, delay_sweep_jobs);
    if (sweep->parsed())
      return Sweep(sweep_file, sweep_param, sweep_values, sweep_controller, sweep_magnitude, sweep_out, sweep_jobs);
    if (evaluate->parsed()) return Evaluate(eval_files, eval_out, eval_set, "", eval_group_logs, eval_jobs);
    if (replay->parsed()) return Replay(ro, replay_out);
    if (render->parsed()) return Render(render_args, render_out, q_leader, q_follower);
    if (run->parsed()) return Run(run_args, duration, run_out);
    if (soak->parsed()) return Soak(soak_o, soak_controllers, soak_parts, soak_fixed_hand, soak_out);
  } catch (const std::bad_alloc&) {
    std::string command = "s4c";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    std::fprintf(stderr, "s4c: error: %s\n", OutOfMemoryMessage("running `" + command + "`").c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4c: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
