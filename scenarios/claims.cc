// The evaluator of the paper's claims: paper_claims.yaml against metrics.json.

#include <s4c/scenarios/claims.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

namespace s4c::scenarios {
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- loading ------------------------------------------------------------------------------

// The claims file is data of the reports, not a configuration struct: it is read field by field
// here, with file, line and field in every refusal.
namespace fields {

std::string Where(const std::string& file, const YAML::Node& node, const std::string& field) {
  std::string s = file;
  if (node.Mark().line >= 0) s += ":" + std::to_string(node.Mark().line + 1);
  return s + ": " + field;
}

YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& file,
                    const std::string& context = "") {
  const YAML::Node n = map[key];
  if (!n) throw ConfigError(Where(file, map, context + key) + ": missing");
  return n;
}

std::string String(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw ConfigError(Where(file, n, field) + ": expected a string");
  return n.as<std::string>();
}

double Double(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw ConfigError(Where(file, n, field) + ": expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw ConfigError(Where(file, n, field) + ": expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    throw ConfigError(Where(file, n, field) + ": expected a number, found '" + n.as<std::string>() + "'");
  }
}

JointVector Vector(const YAML::Node& n, const std::string& file, const std::string& field,
                   int expected_size) {
  if (!n.IsSequence()) throw ConfigError(Where(file, n, field) + ": expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(n.size()) != expected_size)
    throw ConfigError(Where(file, n, field) + ": expected " + std::to_string(expected_size) +
                      " values, found " + std::to_string(n.size()));
  if (n.size() > static_cast<size_t>(kMaxDof))
    throw ConfigError(Where(file, n, field) + ": more than kMaxDof values");
  JointVector v(static_cast<int>(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v(static_cast<int>(i)) = Double(n[i], file, field + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace fields


// The claims file is read by hand (its claims are a tagged union the archive does not model),
// so each mapping is checked here as strictly as the archive checks the others: a mapping where
// one belongs, no key it does not declare (with the archive's did-you-mean), and duplicates
// already refused by yaml::LoadMap.
void RefuseUnknown(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                   const std::string& context) {
  if (!map.IsMap()) {
    const std::string field = context.empty() ? "the top level" : context.substr(0, context.size() - 1);
    throw ConfigError(fields::Where(file, map, field) + ": expected a mapping, found " + yaml::detail::Describe(map));
  }
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    const std::string guess = yaml::NearMiss(key, allowed);
    throw ConfigError(fields::Where(file, kv.first, context + key) + ": unknown key; allowed: " + list +
                      (guess.empty() ? "" : "; did you mean " + guess + "?"));
  }
}

// A claim's (or the defaults') `setting:`: what the run must have been made with. A misspelled
// key or a value of the wrong kind would make the claim match no run and report "not run".
std::map<std::string, json> ReadSetting(const YAML::Node& s, const std::string& file, const std::string& field) {
  static const std::vector<std::string> numbers{"force_gain", "acceleration_scale", "assist_gain"};
  static const std::vector<std::string> names{"model_friction", "protocol", "implementation"};
  std::vector<std::string> allowed = numbers;
  allowed.insert(allowed.end(), names.begin(), names.end());
  RefuseUnknown(s, allowed, file, field + ".");
  std::map<std::string, json> setting;
  for (const auto& kv : s) {
    const std::string key = kv.first.Scalar();
    if (std::find(numbers.begin(), numbers.end(), key) != numbers.end())
      setting[key] = fields::Double(kv.second, file, field + "." + key);
    else
      setting[key] = fields::String(kv.second, file, field + "." + key);
  }
  return setting;
}

bool ReadBool(const YAML::Node& n, const std::string& file, const std::string& field) {
  const std::string text = fields::String(n, file, field);
  if (text != "true" && text != "false")
    throw ConfigError(fields::Where(file, n, field) + ": expected true or false, found '" + text + "'");
  return text == "true";
}

std::string Text(const YAML::Node& map, const std::string& key, const std::string& file, const std::string& ctx,
                 bool required = true) {
  const YAML::Node n = map[key];
  if (!n) {
    if (required) throw ConfigError(file + ": " + ctx + key + ": missing");
    return "";
  }
  return fields::String(n, file, ctx + key);
}

std::vector<std::string> Texts(const YAML::Node& n, const std::string& file, const std::string& field) {
  std::vector<std::string> v;
  if (!n) return v;
  if (!n.IsSequence()) throw ConfigError(fields::Where(file, n, field) + ": expected a list");
  for (size_t i = 0; i < n.size(); ++i) v.push_back(fields::String(n[i], file, field));
  return v;
}

// [[mean, std], ...]
std::vector<MeanStd> Cells(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n || !n.IsSequence()) throw ConfigError(file + ": " + field + ": expected a list of [mean, std]");
  std::vector<MeanStd> cells;
  for (size_t i = 0; i < n.size(); ++i) {
    const JointVector v = fields::Vector(n[i], file, field, 2);
    cells.push_back({v(0), v(1), 0});
  }
  return cells;
}

bool IsNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0';
}

// The metrics that have a group_ twin in evaluate/metrics.json.
bool HasGroupDefinition(const std::string& metric) {
  for (const char* m : {"tracking_nrmse", "leader_impedance", "force_tracking_nrmse", "z11", "estimation_nrmse_leader",
                        "estimation_nrmse_follower"})
    if (metric == m) return true;
  return false;
}

// What `defaults:` gives a transparency claim (free_motion, hard_contact, estimation) that does
// not state it.
struct ClaimDefaults {
  std::string definition = "project";
  std::map<std::string, json> setting;
};

PaperClaim ReadClaim(const YAML::Node& c, const std::string& file, size_t index, const ClaimDefaults& defaults) {
  const std::string ctx = "claims[" + std::to_string(index) + "].";
  RefuseUnknown(c,
                {"id", "text", "where", "experiment", "metric", "joints", "kind", "subject", "others", "direction",
                 "significant", "value", "arm", "estimate", "low", "high", "expected", "tolerance", "setting",
                 "definition"},
                file, ctx);
  PaperClaim p;
  p.id = Text(c, "id", file, ctx);
  const std::string at = ctx + "(" + p.id + ").";
  p.text = Text(c, "text", file, at);
  p.where = Text(c, "where", file, at);
  p.experiment = Text(c, "experiment", file, at);
  p.metric = Text(c, "metric", file, at);
  p.kind = Text(c, "kind", file, at);
  p.subject = Text(c, "subject", file, at, p.kind != "range" && p.kind != "holds");
  if (p.subject.empty()) p.subject = "all";
  p.direction = Text(c, "direction", file, at);
  p.arm = Text(c, "arm", file, at, false);
  p.estimate = Text(c, "estimate", file, at, false);
  p.others = Texts(c["others"], file, at + "others");
  const YAML::Node joints = fields::Required(c, "joints", file, at);
  if (!joints.IsSequence()) throw ConfigError(fields::Where(file, joints, at + "joints") + ": expected a list");
  for (size_t i = 0; i < joints.size(); ++i) {
    const double j = fields::Double(joints[i], file, at + "joints");
    if (j < 1 || j != std::floor(j)) throw ConfigError(fields::Where(file, joints[i], at + "joints") + ": expected joint numbers from 1");
    p.joints.push_back(static_cast<int>(j));
  }
  p.significant = ReadBool(fields::Required(c, "significant", file, at), file, at + "significant");
  if (const YAML::Node v = c["value"]) p.value = ReadBool(v, file, at + "value");
  p.low = Text(c, "low", file, at, p.kind == "range");
  p.high = Text(c, "high", file, at, p.kind == "range");
  p.expected = Text(c, "expected", file, at, p.kind == "ratio");
  if (const YAML::Node t = c["tolerance"]) p.tolerance = fields::Double(t, file, at + "tolerance");
  if (const YAML::Node s = c["setting"]) p.setting = ReadSetting(s, file, at + "setting");
  const bool transparency = p.experiment == "free_motion" || p.experiment == "hard_contact" || p.experiment == "estimation";
  if (transparency) {
    for (const auto& [key, v] : defaults.setting)
      if (!p.setting.count(key)) p.setting[key] = v;
    p.definition = defaults.definition;
  }
  p.definition = Text(c, "definition", file, at, false).empty() ? p.definition : Text(c, "definition", file, at);
  if (p.definition != "project" && p.definition != "group")
    throw ConfigError(fields::Where(file, c["definition"], at + "definition") + ": expected project or group, found '" +
                      p.definition + "'");
  if (p.definition == "group" && transparency && !HasGroupDefinition(p.metric))
    throw ConfigError(fields::Where(file, c["metric"], at + "metric") + ": '" + p.metric +
                      "' has no group definition (definition: group needs one of tracking_nrmse, leader_impedance, "
                      "force_tracking_nrmse, z11, estimation_nrmse_leader, estimation_nrmse_follower)");
  const std::vector<std::string> kinds{"better", "best", "no_difference", "not_better", "range", "ratio", "holds"};
  if (std::find(kinds.begin(), kinds.end(), p.kind) == kinds.end())
    throw ConfigError(fields::Where(file, c["kind"], at + "kind") + ": expected one of better, best, no_difference, "
                      "not_better, range, ratio, holds, found '" + p.kind + "'");
  const std::vector<std::string> experiments{"free_motion", "hard_contact", "estimation", "identification", "stability", "door"};
  if (std::find(experiments.begin(), experiments.end(), p.experiment) == experiments.end())
    throw ConfigError(fields::Where(file, c["experiment"], at + "experiment") + ": expected one of free_motion, "
                      "hard_contact, estimation, identification, stability, door, found '" + p.experiment + "'");
  if (p.direction != "lower" && p.direction != "higher")
    throw ConfigError(fields::Where(file, c["direction"], at + "direction") + ": expected lower or higher");
  if ((p.kind == "better" || p.kind == "not_better" || p.kind == "ratio" || p.kind == "no_difference") && p.others.empty())
    throw ConfigError(file + ": " + at + "others: missing (needed by kind " + p.kind + ")");
  for (const std::string* bound : {&p.low, &p.high})
    if (!bound->empty() && !IsNumber(*bound) && *bound != "table1_max" && *bound != "table3_max")
      throw ConfigError(file + ": " + at + "low/high: expected a number, table1_max or table3_max, found '" + *bound + "'");
  if (!p.expected.empty() && !IsNumber(p.expected) && p.expected != "inverse_one_minus_cf")
    throw ConfigError(file + ": " + at + "expected: expected a number or inverse_one_minus_cf, found '" + p.expected + "'");
  return p;
}

}  // namespace

double PaperClaims::Table1Max(const std::string& arm) const {
  double m = kNaN;
  for (const auto& [a, cells] : table1)
    if (arm.empty() || a == arm)
      for (const auto& c : cells) m = std::isnan(m) ? c.mean : std::max(m, c.mean);
  return m;
}

double PaperClaims::Table3Max() const {
  double m = kNaN;
  for (const auto& [c, arms] : table3)
    for (const auto& [a, cells] : arms)
      for (const auto& cell : cells) m = std::isnan(m) ? cell.mean : std::max(m, cell.mean);
  return m;
}

PaperClaims LoadPaperClaims(const std::string& path_in) {
  const std::string path = path_in.empty() ? ModelPath("scenarios/paper_claims.yaml") : path_in;
  const YAML::Node root = yaml::LoadMap(path, "claims file");
  RefuseUnknown(root, {"defaults", "claims", "tables"}, path, "");
  PaperClaims paper;
  paper.file = path;
  ClaimDefaults defaults;
  if (const YAML::Node d = root["defaults"]) {
    RefuseUnknown(d, {"definition", "setting"}, path, "defaults.");
    if (d["definition"]) defaults.definition = Text(d, "definition", path, "defaults.");
    if (defaults.definition != "project" && defaults.definition != "group")
      throw ConfigError(fields::Where(path, d["definition"], "defaults.definition") + ": expected project or group, found '" +
                        defaults.definition + "'");
    if (const YAML::Node s = d["setting"]) defaults.setting = ReadSetting(s, path, "defaults.setting");
  }
  const YAML::Node claims = fields::Required(root, "claims", path);
  if (!claims.IsSequence()) throw ConfigError(fields::Where(path, claims, "claims") + ": expected a list");
  for (size_t i = 0; i < claims.size(); ++i) {
    paper.claims.push_back(ReadClaim(claims[i], path, i, defaults));
    for (size_t k = 0; k + 1 < paper.claims.size(); ++k)
      if (paper.claims[k].id == paper.claims.back().id)
        throw ConfigError(fields::Where(path, claims[i]["id"], "claims[" + std::to_string(i) + "].id") + ": '" +
                          paper.claims.back().id + "' is used twice");
  }
  const YAML::Node tables = fields::Required(root, "tables", path);
  RefuseUnknown(tables, {"table1", "table3"}, path, "tables.");
  const YAML::Node t1 = fields::Required(tables, "table1", path, "tables.");
  RefuseUnknown(t1, {"leader", "follower"}, path, "tables.table1.");
  for (const auto& kv : t1) {
    const std::string arm = kv.first.as<std::string>();
    paper.table1[arm] = Cells(kv.second, path, "tables.table1." + arm);
  }
  const YAML::Node t3 = fields::Required(tables, "table3", path, "tables.");
  RefuseUnknown(t3, {"joints", "controllers"}, path, "tables.table3.");
  const JointVector joints = fields::Vector(fields::Required(t3, "joints", path, "tables.table3."), path, "tables.table3.joints", -1);
  for (int i = 0; i < joints.size(); ++i) paper.table3_joints.push_back(static_cast<int>(joints(i)));
  const YAML::Node controllers = fields::Required(t3, "controllers", path, "tables.table3.");
  if (!controllers.IsMap())
    throw ConfigError(fields::Where(path, controllers, "tables.table3.controllers") + ": expected a mapping, found " +
                      yaml::detail::Describe(controllers));
  for (const auto& kv : controllers) {
    const std::string c = kv.first.Scalar();
    paper.table3_controllers.push_back(c);
    RefuseUnknown(kv.second, {"leader", "follower"}, path, "tables.table3.controllers." + c + ".");
    for (const char* arm : {"leader", "follower"}) {
      const std::string field = "tables.table3.controllers." + c + "." + arm;
      paper.table3[c][arm] = Cells(kv.second[arm], path, field);
      if (paper.table3[c][arm].size() != paper.table3_joints.size())
        throw ConfigError(path + ": " + field + ": expected one [mean, std] per joint of tables.table3.joints");
    }
  }
  return paper;
}

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kAgrees: return "agrees";
    case Verdict::kDisagrees: return "disagrees";
    case Verdict::kUndecided: return "undecided";
    case Verdict::kNotRun: return "not run";
  }
  return "";
}

// --- the runs a claim can be checked on ---------------------------------------------------

namespace {

// One run of the results: the controllers (or arms) it has, its settings, and its numbers.
struct Run {
  std::string part, label;
  std::string swept;  // a sweep point: the setting swept, which a matching claim must name
  std::vector<std::string> controllers;
  json settings;
  std::function<double(const std::string& metric, const std::string& c, int joint)> value;
  std::function<double(const std::string& metric, const std::string& c, const std::string& o, int joint)> p;
  std::function<std::optional<bool>(const std::string& metric, const std::string& c)> flag;
  std::function<std::string(const std::string& c)> faults;  // "" when it ran without a fault
};

std::string Label(const std::string& name, const json& settings) {
  const double cf = JsonDouble(settings, "force_gain");
  return std::isfinite(cf) ? name + " (Cf " + Num(cf) + ")" : name;
}

std::vector<std::string> Strings(const json& j) {
  std::vector<std::string> v;
  if (j.is_array())
    for (const auto& s : j)
      if (s.is_string()) v.push_back(s.get<std::string>());
  return v;
}

std::vector<Run> EvaluateRuns(const json& evaluate) {
  std::vector<Run> runs;
  if (!evaluate.is_object() || !evaluate.contains("experiments")) return runs;
  std::vector<std::string> order = Strings(evaluate.value("order", json::array()));
  if (order.empty())
    for (const auto& [name, e] : evaluate["experiments"].items()) order.push_back(name);
  for (const auto& name : order) {
    const json& e = evaluate["experiments"][name];
    Run r;
    r.part = "evaluate";
    r.settings = e.value("settings", json::object());
    r.label = Label(name, r.settings);
    r.controllers = Strings(r.settings.value("controllers", json::array()));
    const json* ex = &e;
    r.value = [ex](const std::string& metric, const std::string& c, int j) {
      const json& s = (*ex)["summary"];
      if (!s.contains(metric) || !s[metric].contains(c)) return kNaN;
      return JsonDouble(s[metric][c]["mean"], static_cast<size_t>(j));
    };
    r.p = [ex](const std::string& metric, const std::string& c, const std::string& o, int j) {
      const json& s = (*ex)["summary"];
      if (!s.contains(metric) || !s[metric].contains(c) || !s[metric][c].contains("p") || !s[metric][c]["p"].contains(o))
        return kNaN;
      return JsonDouble(s[metric][c]["p"][o], static_cast<size_t>(j));
    };
    r.flag = [ex](const std::string& metric, const std::string& c) -> std::optional<bool> {
      bool all = true, any = false;
      for (const auto& t : (*ex)["trials"]) {
        if (t.value("controller", "") != c) continue;
        if (!t.contains(metric) || !t[metric].is_boolean()) return std::nullopt;
        any = true;
        all = all && t[metric].get<bool>();
      }
      if (!any) return std::nullopt;
      return all;
    };
    r.faults = [ex](const std::string& c) {
      int n = 0, f = 0;
      for (const auto& t : (*ex)["trials"])
        if (t.value("controller", "") == c) ++n, f += t.value("faults", 0) > 0;
      return f ? c + " faulted in " + std::to_string(f) + " of " + std::to_string(n) + " trials" : std::string();
    };
    runs.push_back(r);
  }
  return runs;
}

std::vector<Run> DoorRuns(const json& door) {
  std::vector<Run> runs;
  if (!door.is_object() || !door.contains("controllers")) return runs;
  Run r;
  r.part = "door";
  r.settings = door.value("settings", json::object());
  r.label = Label("door", r.settings);
  r.controllers = Strings(r.settings.value("controllers", json::array()));
  if (r.controllers.empty())
    for (const auto& [c, m] : door["controllers"].items()) r.controllers.push_back(c);
  const json* d = &door;
  // door_<key> names a key of the controller's entry.
  auto key = [](const std::string& metric) { return metric.rfind("door_", 0) == 0 ? metric.substr(5) : metric; };
  r.value = [d, key](const std::string& metric, const std::string& c, int j) {
    const json& m = (*d)["controllers"].value(c, json::object());
    return JsonDouble(m.value(key(metric), json()), static_cast<size_t>(j));
  };
  r.p = [](const std::string&, const std::string&, const std::string&, int) { return kNaN; };
  r.flag = [d, key](const std::string& metric, const std::string& c) -> std::optional<bool> {
    const json& m = (*d)["controllers"].value(c, json::object());
    const json v = m.value(key(metric), json());
    if (!v.is_boolean()) return std::nullopt;
    return v.get<bool>();
  };
  r.faults = [d](const std::string& c) {
    const int f = (*d)["controllers"].value(c, json::object()).value("faults", 0);
    return f ? c + " faulted (" + std::to_string(f) + " cycles)" : std::string();
  };
  runs.push_back(r);
  return runs;
}

// The identification runs: one per model; the arms play the controllers' part.
std::vector<Run> IdentifyRuns(const std::vector<std::pair<std::string, const json*>>& parts,
                              const std::string& estimate_default) {
  std::vector<Run> runs;
  for (const auto& [folder, data] : parts) {
    if (!data->is_object() || !data->contains("arms")) continue;
    Run r;
    r.part = "identify";
    r.settings = {{"model_friction", data->value("terms", "")}};
    r.label = folder + " (" + data->value("terms", "") + ")";
    r.controllers = Strings(data->value("arm_order", json::array()));
    const json* d = data;
    r.value = [d, estimate_default](const std::string& metric, const std::string& arm, int j) {
      const json& a = (*d)["arms"].value(arm, json::object());
      if (metric == "base_parameter_count") return JsonDouble(a, "base_count");
      if (metric != "identification_nrmse") return kNaN;
      // metric@estimate: the caller folds the estimate into the metric name.
      return JsonDouble(a["table1"].value(estimate_default, json::object()).value("mean", json()), static_cast<size_t>(j));
    };
    r.p = [](const std::string&, const std::string&, const std::string&, int) { return kNaN; };
    r.flag = [](const std::string&, const std::string&) -> std::optional<bool> { return std::nullopt; };
    r.faults = [](const std::string&) { return std::string(); };
    runs.push_back(r);
  }
  return runs;
}

// One run per point of each sweep: the swept setting replaced by the point's value.
std::vector<Run> SweepRuns(const json& sweep) {
  std::vector<Run> runs;
  if (!sweep.is_object() || !sweep.contains("sweeps")) return runs;
  for (const auto& [parameter, s] : sweep["sweeps"].items()) {
    const std::string key = parameter == "cf" ? "force_gain" : "acceleration_scale";
    for (const auto& point : s["points"]) {
      Run r;
      r.part = "sweep";
      r.settings = s.value("settings", json::object());
      r.settings[key] = point["value"];
      r.swept = key;
      r.label = "sweep " + s.value("label", parameter) + " = " + Num(JsonDouble(point, "value")) + " (" +
                s.value("experiment", "") + ", magnitude " + std::to_string(s.value("magnitude", 0)) + ", 1 trial)";
      r.controllers = {s.value("controller", "")};
      const json pt = point;
      r.value = [pt](const std::string& metric, const std::string&, int j) {
        return JsonDouble(pt.value(metric, json()), static_cast<size_t>(j));
      };
      r.p = [](const std::string&, const std::string&, const std::string&, int) { return kNaN; };
      r.flag = [pt](const std::string& metric, const std::string&) -> std::optional<bool> {
        if (!pt.contains(metric) || !pt[metric].is_boolean()) return std::nullopt;
        return pt[metric].get<bool>();
      };
      r.faults = [pt](const std::string& c) {
        return pt.value("faults", 0) ? c + " faulted" : std::string();
      };
      runs.push_back(r);
    }
  }
  return runs;
}

bool Matches(const PaperClaim& claim, const Run& run) {
  if (!run.swept.empty() && !claim.setting.count(run.swept)) return false;
  for (const auto& [key, want] : claim.setting) {
    if (!run.settings.contains(key)) return false;
    const json& have = run.settings[key];
    if (want.is_number()) {
      if (!have.is_number() || std::fabs(have.get<double>() - want.get<double>()) > 1e-9) return false;
    } else if (!have.is_string() || have.get<std::string>() != want.get<std::string>()) {
      return false;
    }
  }
  return true;
}

// --- deciding one claim on one run --------------------------------------------------------

std::string JointName(int j) { return "J" + std::to_string(j); }

struct Decision {
  Verdict verdict = Verdict::kAgrees;
  std::string sim, why;
  // A failed condition decides; an undecidable one decides only when nothing failed.
  void Fail(const std::string& reason) {
    if (verdict != Verdict::kDisagrees) verdict = Verdict::kDisagrees, why = reason;
  }
  void Undecided(const std::string& reason) {
    if (verdict == Verdict::kAgrees) verdict = Verdict::kUndecided, why = reason;
  }
};

bool Better(const PaperClaim& c, double a, double b) { return c.direction == "lower" ? a < b : a > b; }

double Bound(const PaperClaims& paper, const PaperClaim& c, const std::string& text, const std::string& arm) {
  if (text == "table1_max") return paper.Table1Max(arm.empty() ? c.arm : arm);
  if (text == "table3_max") return paper.Table3Max();
  return std::strtod(text.c_str(), nullptr);
}

std::vector<std::string> Subjects(const PaperClaim& c, const Run& run) {
  if (c.subject != "all") return {c.subject};
  if (!c.arm.empty()) return {c.arm};
  return run.controllers;
}

// The metrics.json key `c` is decided on in `run`: the group_ twin on an evaluation run when the
// claim is compared on the group's definition.
std::string MetricKey(const PaperClaim& c, const Run& run) {
  return run.part == "evaluate" && c.definition == "group" && HasGroupDefinition(c.metric) ? "group_" + c.metric : c.metric;
}

Decision Decide(const PaperClaims& paper, const PaperClaim& c, const Run& run) {
  Decision d;
  std::ostringstream sim;
  const std::string metric = MetricKey(c, run);
  auto missing = [&](const std::string& who) {
    d.verdict = Verdict::kNotRun;
    d.why = "this run has no " + metric + " for " + who;
  };
  auto has = [&](const std::string& who) { return std::find(run.controllers.begin(), run.controllers.end(), who) != run.controllers.end(); };

  if (c.kind == "better" || c.kind == "best" || c.kind == "not_better") {
    std::vector<std::string> others = c.others;
    if (c.kind == "best") {
      others.clear();
      for (const auto& o : run.controllers)
        if (o != c.subject) others.push_back(o);
    }
    if (!has(c.subject)) {
      missing(c.subject);
      return d;
    }
    const bool not_better = c.kind == "not_better";
    for (size_t ji = 0; ji < c.joints.size(); ++ji) {
      const int j = c.joints[ji] - 1;
      const double own = run.value(metric, c.subject, j);
      sim << (ji ? "; " : "") << JointName(j + 1) << ": " << c.subject << " " << Num(own) << " vs";
      for (size_t k = 0; k < others.size(); ++k) {
        const std::string& o = others[k];
        if (!has(o)) {
          missing(o);
          return d;
        }
        const double v = run.value(metric, o, j), p = run.p(metric, c.subject, o, j);
        sim << (k ? ", " : " ") << o << " " << Num(v);
        if (std::isfinite(p)) sim << " (p " << Num(p, 2) << ")";
        const bool direction = Better(c, own, v);
        const bool significant = std::isfinite(p) && p < kSignificance;
        if (!std::isfinite(own) || !std::isfinite(v)) {
          d.Undecided(JointName(j + 1) + ": a value is undefined");
        } else if (not_better) {
          if (direction && significant) d.Fail(JointName(j + 1) + ": significantly better than " + o);
        } else if (!direction) {
          d.Fail(JointName(j + 1) + ": not " + c.direction + " than " + o);
        } else if (c.significant && !std::isfinite(p)) {
          d.Undecided(JointName(j + 1) + ": no test against " + o + " (fewer than two trials)");
        } else if (c.significant && !significant) {
          d.Fail(JointName(j + 1) + ": not significant against " + o + " (p " + Num(p, 2) + ")");
        }
      }
    }
    if (!not_better) {
      const std::string faults = run.faults(c.subject);
      if (!faults.empty()) {
        sim << "; " << faults;
        d.Fail(faults);
      }
    }
  } else if (c.kind == "no_difference") {
    std::vector<std::pair<std::string, std::string>> pairs;
    if (c.subject == "all") {
      for (size_t a = 0; a < c.others.size(); ++a)
        for (size_t b = a + 1; b < c.others.size(); ++b) pairs.emplace_back(c.others[a], c.others[b]);
    } else {
      for (const auto& o : c.others) pairs.emplace_back(c.subject, o);
    }
    for (const auto& [a, b] : pairs)
      if (!has(a) || !has(b)) {
        missing(has(a) ? b : a);
        return d;
      }
    for (size_t ji = 0; ji < c.joints.size(); ++ji) {
      const int j = c.joints[ji] - 1;
      double smallest = kNaN;
      std::string at;
      for (const auto& [a, b] : pairs) {
        const double p = run.p(metric, a, b, j);
        if (!std::isfinite(p)) d.Undecided(JointName(j + 1) + ": no test of " + a + " against " + b);
        if (std::isfinite(p) && (std::isnan(smallest) || p < smallest)) smallest = p, at = a + " vs " + b;
        if (std::isfinite(p) && p < kSignificance) d.Fail(JointName(j + 1) + ": " + a + " vs " + b + " differ (p " + Num(p, 2) + ")");
      }
      sim << (ji ? "; " : "") << JointName(j + 1) << ": ";
      if (pairs.size() == 1)
        sim << pairs[0].first << " " << Num(run.value(metric, pairs[0].first, j)) << " vs " << pairs[0].second << " "
            << Num(run.value(metric, pairs[0].second, j)) << " (p " << Num(smallest, 2) << ")";
      else
        sim << "smallest p " << Num(smallest, 2) << " (" << at << ")";
    }
  } else if (c.kind == "range") {
    const std::vector<int> joints = c.joints.empty() ? std::vector<int>{1} : c.joints;  // else: the value at index 0
    double lo = kNaN, hi = kNaN, low = kNaN, high = kNaN;
    std::string outside;
    for (const auto& s : Subjects(c, run)) {
      if (!has(s)) {
        missing(s);
        return d;
      }
      low = Bound(paper, c, c.low, s), high = Bound(paper, c, c.high, s);
      for (int jj : joints) {
        const double v = run.value(metric, s, jj - 1);
        const std::string who = (c.subject == "all" && c.arm.empty() && run.controllers.size() > 1 ? s + " " : "") +
                                (c.joints.empty() ? "" : JointName(jj) + " ");
        if (!std::isfinite(v)) {
          d.Undecided(who + "undefined");
          continue;
        }
        lo = std::isnan(lo) ? v : std::min(lo, v);
        hi = std::isnan(hi) ? v : std::max(hi, v);
        if (v < low || v > high) {
          outside += (outside.empty() ? "" : ", ") + who + Num(v);
          d.Fail("");
        }
      }
    }
    sim << (lo == hi ? Num(lo) : Num(lo) + " to " + Num(hi)) << " (the paper's bound [" << Num(low) << ", " << Num(high) << "])";
    if (!outside.empty()) sim << "; outside: " << outside;
  } else if (c.kind == "ratio") {
    const std::string& o = c.others[0];
    if (!has(c.subject) || !has(o)) {
      missing(has(c.subject) ? o : c.subject);
      return d;
    }
    double expected = std::strtod(c.expected.c_str(), nullptr);
    if (c.expected == "inverse_one_minus_cf") expected = 1.0 / (1.0 - JsonDouble(run.settings, "force_gain"));
    for (size_t ji = 0; ji < c.joints.size(); ++ji) {
      const int j = c.joints[ji] - 1;
      const double ratio = run.value(metric, c.subject, j) / run.value(metric, o, j);
      sim << (ji ? "; " : "") << JointName(j + 1) << ": " << Num(ratio);
      if (!std::isfinite(ratio) || !std::isfinite(expected))
        d.Undecided(JointName(j + 1) + ": undefined");
      else if (std::fabs(ratio / expected - 1.0) > c.tolerance)
        d.Fail(JointName(j + 1) + ": ratio " + Num(ratio) + " not within " + Num(100 * c.tolerance) + " % of " + Num(expected));
    }
    sim << " (expected " << Num(expected) << " +- " << Num(100 * c.tolerance) << " %)";
  } else if (c.kind == "holds") {
    bool first = true;
    for (const auto& s : Subjects(c, run)) {
      if (!has(s)) {
        missing(s);
        return d;
      }
      const std::optional<bool> v = run.flag(metric, s);
      if (!v) {
        missing(s);
        return d;
      }
      if (*v != c.value) {
        d.Fail("");
        sim << (first ? "" : ", ") << s << ": " << metric << " " << (*v ? "true" : "false");
        first = false;
      }
    }
    if (first) sim << (c.subject == "all" ? "every controller" : c.subject) << ": " << metric << " " << (c.value ? "true" : "false");
    if (run.part == "evaluate") {
      // Say which trials broke it.
      for (const auto& s : Subjects(c, run)) {
        const std::string f = run.faults(s);
        if (!f.empty()) sim << "; " << f;
      }
    }
  }
  d.sim = d.verdict == Verdict::kNotRun ? d.why : sim.str();
  return d;
}

bool Sweepable(const std::string& key) { return key == "force_gain" || key == "acceleration_scale"; }

std::string Out(const ResultsData& data, const std::string& sub) {
  return data.out.empty() ? "" : " --out " + (data.out + "/" + sub);
}

// The command that would produce the data of a claim nobody ran, or why there is none.
std::string Command(const PaperClaim& c, const ResultsData& data, std::string* part) {
  if (c.experiment == "free_motion" || c.experiment == "hard_contact" || c.experiment == "estimation") {
    *part = "evaluate";
    const bool group = c.setting.count("protocol") && c.setting.at("protocol") == json("group");
    const std::string file = std::string("scenarios/") + (c.experiment == "free_motion" ? "free_motion" : "hard_contact") +
                             (group ? "_group" : "") + ".yaml";
    // With an evaluation that lacks the experiment, that experiment alone.
    return "`s4c evaluate" + (data.evaluate.is_null() ? "" : " " + file) + Out(data, "evaluate") + "`";
  }
  if (c.experiment == "identification") {
    *part = "identify";
    return "`s4c reproduce --only identify" + (data.out.empty() ? "" : " --out " + data.out) + "`";
  }
  if (c.experiment == "door") {
    *part = "door";
    return "`s4c door" + Out(data, "door") + "`";
  }
  // Stability: a sweep of the one setting a sweep can change.
  *part = "sweep";
  std::string blocked;
  for (const auto& [key, v] : c.setting)
    if (!Sweepable(key)) blocked += (blocked.empty() ? "" : ", ") + key;
  if (!blocked.empty())
    return "no command yet: " + blocked + " is not a setting of a scenario file or a sweep";
  for (const auto& [key, v] : c.setting)
    if (Sweepable(key) && c.subject != "all")
      return "`s4c sweep --parameter " + std::string(key == "force_gain" ? "cf" : "alpha") + " --values " +
             Num(v.get<double>()) + " --controller " + c.subject + Out(data, "sweep") + "`";
  return "`s4c evaluate" + Out(data, "evaluate") + "`";
}

}  // namespace

std::vector<ClaimCheck> CheckClaims(const PaperClaims& paper, const ResultsData& data) {
  const std::vector<Run> evaluate = EvaluateRuns(data.evaluate), door = DoorRuns(data.door), sweep = SweepRuns(data.sweep);
  std::vector<ClaimCheck> checks;
  for (const PaperClaim& c : paper.claims) {
    std::vector<Run> candidates;
    if (c.experiment == "free_motion" || c.experiment == "hard_contact" || c.experiment == "estimation") {
      const std::string kind = c.experiment == "free_motion" ? "free_motion" : "hard_contact";
      for (const Run& r : evaluate)
        if (r.settings.value("kind", "") == kind) candidates.push_back(r);
    } else if (c.experiment == "identification") {
      candidates = IdentifyRuns({{"identify", &data.identify}, {"identify/coulomb", &data.identify_coulomb}},
                                c.estimate.empty() ? "ols" : c.estimate);
    } else if (c.experiment == "stability") {
      candidates = evaluate;
      if (c.subject != "all") candidates.insert(candidates.end(), sweep.begin(), sweep.end());
    } else if (c.experiment == "door") {
      candidates = door;
    }
    bool any = false;
    for (const Run& r : candidates) {
      if (!Matches(c, r)) continue;
      const Decision d = Decide(paper, c, r);
      checks.push_back({&c, r.part, r.label, d.verdict, d.sim, d.why, r.settings.value("protocol", ""),
                        r.settings.value("implementation", ""), MetricKey(c, r)});
      any = true;
    }
    if (!any) {
      ClaimCheck check{&c, "", "", Verdict::kNotRun, "", "", "", "", c.metric};
      check.sim = Command(c, data, &check.part);
      check.why = "no run with its data";
      checks.push_back(check);
    }
  }
  return checks;
}

json ClaimsJson(const std::vector<ClaimCheck>& checks) {
  json j;
  j["checks"] = json::array();
  std::map<std::string, int> counts;
  std::set<std::string> claims;
  for (const auto& c : checks) {
    j["checks"].push_back({{"id", c.claim->id},
                           {"text", c.claim->text},
                           {"where", c.claim->where},
                           {"significant", c.claim->significant},
                           {"part", c.part},
                           {"run", c.run},
                           {"verdict", ToString(c.verdict)},
                           {"sim", c.sim},
                           {"why", c.why},
                           {"definition", c.claim->definition},
                           {"metric", c.metric},
                           {"protocol", c.protocol},
                           {"implementation", c.implementation}});
    ++counts[ToString(c.verdict)];
    claims.insert(c.claim->id);
  }
  for (Verdict v : {Verdict::kAgrees, Verdict::kDisagrees, Verdict::kUndecided, Verdict::kNotRun})
    j["counts"][ToString(v)] = counts[ToString(v)];
  j["claims"] = claims.size();
  return j;
}

std::string ClaimsMarkdown(const json& checks_json, const std::set<std::string>& parts, bool not_run,
                           const std::string& except_protocol) {
  std::ostringstream md;
  std::map<std::string, int> counts;
  std::set<std::string> ids;
  std::ostringstream rows;
  for (const auto& c : checks_json.value("checks", json::array())) {
    if (!parts.empty() && !parts.count(c.value("part", ""))) continue;
    const std::string verdict = c.value("verdict", "");
    if (!not_run && verdict == "not run") continue;
    if (!except_protocol.empty() && c.value("protocol", "") == except_protocol) continue;
    ++counts[verdict];
    ids.insert(c.value("id", ""));
    const std::string shown = verdict == "agrees" ? "yes" : verdict == "disagrees" ? "**no**" : "*" + verdict + "*";
    std::string sim = c.value("sim", "");
    if (verdict != "agrees" && verdict != "not run" && !c.value("why", "").empty()) sim += " — " + c.value("why", "");
    const std::string text = c.value("text", "");
    const bool says = text.find("p < 0.05") != std::string::npos;
    rows << "| " << text << (c.value("significant", false) && !says ? " (p < 0.05)" : "") << " | "
         << c.value("where", "") << " | " << (c.value("run", "").empty() ? "—" : c.value("run", "")) << " | " << sim
         << " | " << shown << " |\n";
  }
  md << ids.size() << " claims of the paper in " << counts["agrees"] + counts["disagrees"] + counts["undecided"] + counts["not run"]
     << " checks: " << counts["agrees"] << " agree, " << counts["disagrees"] << " disagree, "
     << (counts["undecided"] ? std::to_string(counts["undecided"]) + " undecided, " : "") << counts["not run"]
     << " not run" << (counts["not run"] ? " (the sim column gives the command that would check them)" : "") << ".\n\n"
     << "| the paper's claim | where | run | sim | agrees |\n|---|---|---|---|---|\n"
     << rows.str();
  return md.str();
}

std::string ClaimsSideBySideMarkdown(const json& checks_json, const std::string& protocol) {
  // claim id -> (implementation -> cells), in the claims' order.
  std::vector<std::string> ids;
  std::map<std::string, std::map<std::string, std::string>> cells;
  std::map<std::string, json> first;
  std::map<std::string, std::map<std::string, int>> counts;
  for (const auto& c : checks_json.value("checks", json::array())) {
    if (c.value("part", "") != "evaluate" || c.value("protocol", "") != protocol) continue;
    const std::string id = c.value("id", ""), impl = c.value("implementation", "");
    if (!first.count(id)) ids.push_back(id), first[id] = c;
    const std::string verdict = c.value("verdict", "");
    ++counts[impl][verdict];
    const std::string shown = verdict == "agrees" ? "yes" : verdict == "disagrees" ? "**no**" : "*" + verdict + "*";
    std::string sim = c.value("sim", "");
    if (verdict != "agrees" && !c.value("why", "").empty()) sim += " — " + c.value("why", "");
    std::string& cell = cells[id][impl];
    cell += (cell.empty() ? "" : "<br>") + c.value("run", "") + ": " + sim + " → " + shown;
  }
  std::ostringstream md;
  for (const char* impl : {"paper", "group"}) {
    auto& n = counts[impl];
    md << "- implementation " << impl << ": " << n["agrees"] << " agree, " << n["disagrees"] << " disagree, "
       << n["undecided"] << " undecided\n";
  }
  md << "\n| the paper's claim | where | metric | paper's-text implementation | group's implementation |\n"
        "|---|---|---|---|---|\n";
  for (const auto& id : ids) {
    const json& c = first[id];
    const std::string text = c.value("text", "");
    const bool says = text.find("p < 0.05") != std::string::npos;
    md << "| " << text << (c.value("significant", false) && !says ? " (p < 0.05)" : "") << " | " << c.value("where", "")
       << " | `" << c.value("metric", "") << "` | " << (cells[id].count("paper") ? cells[id]["paper"] : "—") << " | "
       << (cells[id].count("group") ? cells[id]["group"] : "—") << " |\n";
  }
  return md.str();
}

namespace {

std::string Mark(double sim, const MeanStd& paper) {
  if (!std::isfinite(sim)) return "n/a";
  if (std::fabs(sim - paper.mean) <= paper.std) return "within";
  return sim > paper.mean ? "above" : "below";
}

std::string Cell(double mean, double std) { return Num(mean) + " (" + Num(std) + ")"; }

}  // namespace

std::string TableThreeMarkdown(const PaperClaims& paper, const json& e, const std::string& definition) {
  std::ostringstream md;
  md << "Each cell: the sim's mean (std) over the trials, the paper's mean (std), and whether the sim's mean is "
        "within the paper's mean +- its std, above or below it.\n\n| controller |";
  for (const char* arm : {"leader", "follower"})
    for (int j : paper.table3_joints) md << " " << arm << " J" << j << " |";
  md << "\n|---|";
  for (size_t i = 0; i < 2 * paper.table3_joints.size(); ++i) md << "---|";
  md << "\n";
  int within = 0, cells = 0;
  const json& summary = e.value("summary", json::object());
  std::vector<std::string> controllers = Strings(e.value("settings", json::object()).value("controllers", json::array()));
  for (const auto& c : controllers) {
    md << "| " << c << " |";
    for (const char* arm : {"leader", "follower"}) {
      const std::string key = (definition == "group" ? "group_estimation_nrmse_" : "estimation_nrmse_") + std::string(arm);
      const json& s = summary.value(key, json::object()).value(c, json::object());
      for (size_t k = 0; k < paper.table3_joints.size(); ++k) {
        const size_t j = static_cast<size_t>(paper.table3_joints[k] - 1);
        const double mean = JsonDouble(s.value("mean", json()), j), std = JsonDouble(s.value("std", json()), j);
        md << " " << Cell(mean, std);
        const auto pc = paper.table3.find(c);
        if (pc != paper.table3.end()) {
          const MeanStd& p = pc->second.at(arm)[k];
          const std::string mark = Mark(mean, p);
          within += mark == "within";
          ++cells;
          md << "; paper " << Cell(p.mean, p.std) << ", " << (mark == "within" ? mark : "**" + mark + "**");
        }
        md << " |";
      }
    }
    md << "\n";
  }
  md << "\n" << within << " of " << cells << " cells within the paper's mean +- std.\n";
  return md.str();
}

std::string TableOneMarkdown(const PaperClaims& paper, const json& identify, const std::string& estimate) {
  std::ostringstream md;
  const std::vector<std::string> arms = Strings(identify.value("arm_order", json::array()));
  md << "| joint |";
  for (const auto& a : arms) md << " " << a << " | paper |";
  md << "\n|---|";
  for (size_t i = 0; i < arms.size(); ++i) md << "---|---|";
  md << "\n";
  size_t dof = 0;
  for (const auto& a : arms)
    dof = std::max(dof, identify["arms"][a]["table1"].value(estimate, json::object()).value("mean", json::array()).size());
  for (size_t j = 0; j < dof; ++j) {
    md << "| J" << j + 1 << " |";
    for (const auto& a : arms) {
      const json& t = identify["arms"][a]["table1"].value(estimate, json::object());
      const double mean = JsonDouble(t.value("mean", json()), j);
      md << " " << Num(mean, 2, 'f') << " (" << Num(JsonDouble(t.value("std", json()), j), 2, 'f') << ") |";
      const auto p = paper.table1.find(a);
      if (p != paper.table1.end() && j < p->second.size()) {
        const std::string mark = Mark(mean, p->second[j]);
        md << " " << Num(p->second[j].mean, 2, 'f') << " (" << Num(p->second[j].std, 2, 'f') << "), "
           << (mark == "within" ? mark : "**" + mark + "**") << " |";
      } else {
        md << " — |";
      }
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace s4c::scenarios
