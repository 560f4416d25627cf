#include <s4c/scenarios/group_log.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/bilateral.h>
#include <s4c/scenarios/experiments.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace s4c::scenarios {

namespace {

constexpr std::array<std::pair<int, Architecture>, 6> kUNumbers{{{1, Architecture::k2cGC},
                                                                 {2, Architecture::k2cDC},
                                                                 {3, Architecture::k4cGC},
                                                                 {4, Architecture::k4cDC},
                                                                 {7, Architecture::k2cGCFF},
                                                                 {8, Architecture::k2cGCLFB}}};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) out.push_back(Trim(item));
  if (!s.empty() && s.back() == ',') out.push_back("");
  return out;
}

// One field as a finite number; false with `why` otherwise.
bool ParseField(const std::string& text, double* v, std::string* why) {
  if (text.empty()) {
    *why = "an empty field";
    return false;
  }
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    *why = "'" + text + "'";
    return false;
  }
  if (!std::isfinite(*v)) {
    *why = "'" + text + "' (not finite)";
    return false;
  }
  return true;
}

std::string Joints(const std::string& prefix, int dof) {
  std::string s;
  for (int j = 1; j <= dof; ++j) s += ", " + prefix + ".J" + std::to_string(j);
  return s;
}

// The rows of one data file, `width` numbers each.
Eigen::MatrixXd ReadTable(const fs::path& path, int width) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open (a group log folder holds config.txt, kinematics.txt, dynamics.txt)");
  std::vector<double> values;
  std::string line;
  int number = 0, blank = 0;
  while (std::getline(in, line)) {
    ++number;
    if (Trim(line).empty()) {
      if (!blank) blank = number;
      continue;
    }
    if (blank)
      throw ConfigError(path.string() + ":" + std::to_string(blank) + ": empty line before the end of the data");
    const std::vector<std::string> fields = SplitCommas(line);
    if (static_cast<int>(fields.size()) != width)
      throw ConfigError(path.string() + ":" + std::to_string(number) + ": expected " + std::to_string(width) +
                        " comma-separated columns, found " + std::to_string(fields.size()));
    for (int c = 0; c < width; ++c) {
      double v;
      std::string why;
      if (!ParseField(fields[c], &v, &why))
        throw ConfigError(path.string() + ":" + std::to_string(number) + ": column " + std::to_string(c + 1) +
                          ": expected a finite number, found " + why);
      values.push_back(v);
    }
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(values.size()) / width;
  return Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), rows, width);
}

JointVector ParseJoints(const std::string& file, int line, const std::string& key, const std::string& value) {
  const std::vector<std::string> items = SplitCommas(value);
  if (items.empty() || static_cast<int>(items.size()) > kMaxDof)
    throw ConfigError(file + ":" + std::to_string(line) + ": " + key + ": expected 1.." + std::to_string(kMaxDof) +
                      " comma-separated numbers, found '" + value + "'");
  JointVector v(static_cast<int>(items.size()));
  for (size_t i = 0; i < items.size(); ++i) {
    std::string why;
    if (!ParseField(items[i], &v(static_cast<int>(i)), &why))
      throw ConfigError(file + ":" + std::to_string(line) + ": " + key + "[" + std::to_string(i) +
                        "]: expected a finite number, found " + why);
  }
  return v;
}

double ParseNumber(const std::string& file, int line, const std::string& key, const std::string& value) {
  double v;
  std::string why;
  if (!ParseField(value, &v, &why))
    throw ConfigError(file + ":" + std::to_string(line) + ": " + key + ": expected a finite number, found " + why);
  return v;
}

GroupLogConfig ReadConfig(const fs::path& path, std::vector<std::string>* notes) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open (a group log folder holds config.txt, kinematics.txt, dynamics.txt)");
  const std::string file = path.string();
  GroupLogConfig c;
  std::map<std::string, int> seen;
  std::map<std::string, std::pair<int, std::string>> columns;
  std::string line;
  int number = 0;
  bool has_side = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = Trim(line.substr(0, line.find('#')));
    if (text.empty()) continue;
    const auto eq = text.find('=');
    if (eq == std::string::npos)
      throw ConfigError(file + ":" + std::to_string(number) + ": expected 'key = value', found '" + text + "'");
    const std::string key = Trim(text.substr(0, eq)), value = Trim(text.substr(eq + 1));
    const std::string at = file + ":" + std::to_string(number) + ": ";
    if (seen.count(key))
      throw ConfigError(at + key + ": given twice (first on line " + std::to_string(seen[key]) + ")");
    seen[key] = number;
    if (key == "side") {
      if (value == "leader") c.side = Role::kLeader;
      else if (value == "follower") c.side = Role::kFollower;
      else throw ConfigError(at + "side: expected leader or follower, found '" + value + "'");
      has_side = true;
    } else if (key == "controller") {
      if (value.empty()) throw ConfigError(at + "controller: expected u<N> or a controller name, found nothing");
      c.controller = value;
    } else if (key == "dof") {
      const double d = ParseNumber(file, number, key, value);
      if (d != std::floor(d) || d < 1 || d > kMaxDof)
        throw ConfigError(at + "dof: expected a whole number in 1.." + std::to_string(kMaxDof) + ", found " + value);
      c.dof = static_cast<int>(d);
    } else if (key == "rate") {
      c.rate = ParseNumber(file, number, key, value);
      if (!(c.rate > 0)) throw ConfigError(at + "rate: expected > 0 Hz, found " + value);
    } else if (key == "kinematics" || key == "dynamics") {
      columns[key] = {number, value};
    } else if (key == "kp" || key == "ki" || key == "kd" || key == "limit" || key == "sync_pose") {
      JointVector v = ParseJoints(file, number, key, value);
      (key == "kp" ? c.kp : key == "ki" ? c.ki : key == "kd" ? c.kd : key == "limit" ? c.limit : c.sync_pose) = v;
    } else if (key == "force_gain") {
      c.force_gain = ParseNumber(file, number, key, value);
    } else if (key == "sim_seed") {
      const double s = ParseNumber(file, number, key, value);
      if (s != std::floor(s) || s < 0 || s > 9.007e15)
        throw ConfigError(at + "sim_seed: expected a whole number >= 0, found " + value);
      c.sim_seed = static_cast<std::uint64_t>(s);
    } else {
      notes->push_back(file + ":" + std::to_string(number) + ": unknown key '" + key +
                       "' ignored (known: side, controller, dof, rate, kinematics, dynamics, kp, ki, kd, limit, "
                       "force_gain, sync_pose, sim_seed)");
    }
  }
  if (!has_side) throw ConfigError(file + ": side: required (leader or follower), not found");
  // Checked after dof is known, wherever it was written.
  for (const auto& [key, where] : columns) {
    const std::string expected = key == "kinematics" ? KinematicsColumns(c.dof) : DynamicsColumns(c.dof);
    std::vector<std::string> found = SplitCommas(where.second), want = SplitCommas(expected);
    if (found != want)
      throw ConfigError(file + ":" + std::to_string(where.first) + ": " + key + ": expected the columns '" + expected +
                        "', found '" + where.second + "'");
  }
  for (const auto* v : {&c.kp, &c.ki, &c.kd, &c.limit, &c.sync_pose})
    if (v->size() != 0 && v->size() != c.dof) {
      const char* name = v == &c.kp ? "kp" : v == &c.ki ? "ki" : v == &c.kd ? "kd" : v == &c.limit ? "limit" : "sync_pose";
      throw ConfigError(file + ":" + std::to_string(seen[name]) + ": " + name + ": expected " + std::to_string(c.dof) +
                        " values (dof), found " + std::to_string(v->size()));
    }
  return c;
}

// The shortest of 15 or 17 significant digits that reads back as the same double: 0.002 stays
// 0.002, and nothing is lost.
const char* Exact(double v, char (&b)[32]) {
  std::snprintf(b, sizeof(b), "%.15g", v);
  if (std::strtod(b, nullptr) != v) std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

void WriteRow(AtomicFile* f, std::string* line, double t, std::initializer_list<const Eigen::MatrixXd*> blocks, int row) {
  char b[32];
  line->assign(Exact(t, b));
  for (const Eigen::MatrixXd* m : blocks)
    for (int j = 0; j < m->cols(); ++j) {
      *line += ',';
      *line += Exact((*m)(row, j), b);
    }
  *line += '\n';
  f->Write(*line);
}

std::string JoinNumbers(const JointVector& v) {
  std::string s;
  char b[32];
  for (int j = 0; j < v.size(); ++j) s += std::string(j ? ", " : "") + Exact(v(j), b);
  return s;
}

}  // namespace

GroupLog GroupLog::Sized(int rows, int dof) {
  GroupLog g;
  g.config.dof = dof;
  g.t.setZero(rows);
  for (Eigen::MatrixXd* m : {&g.desired, &g.feedback, &g.tau_cmd, &g.tau_sum, &g.gravity, &g.model, &g.ext_own, &g.ext_other})
    m->setZero(rows, dof);
  return g;
}

std::string KinematicsColumns(int dof) { return "t" + Joints("q_desired", dof) + Joints("q_feedback", dof); }

std::string DynamicsColumns(int dof) {
  return "t" + Joints("tau_cmd", dof) + Joints("tau_sum", dof) + Joints("gravity", dof) + Joints("model", dof) +
         Joints("ext_own", dof) + Joints("ext_other", dof);
}

int UNumber(Architecture a) {
  for (const auto& [n, arch] : kUNumbers)
    if (arch == a) return n;
  return 0;
}

Architecture ArchitectureOfU(int n) {
  for (const auto& [u, arch] : kUNumbers)
    if (u == n) return arch;
  std::string known;
  for (const auto& [u, arch] : kUNumbers) known += (known.empty() ? "" : ", ") + ("u" + std::to_string(u)) + " " + ToString(arch);
  throw ConfigError("controller u" + std::to_string(n) + ": not one of the group's numbers (" + known + ")");
}

std::string ControllerOfFolder(const std::string& name) {
  std::string found;
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] != 'u' && name[i] != 'U') continue;
    if (i > 0 && std::isalnum(static_cast<unsigned char>(name[i - 1]))) continue;
    size_t k = i + 1;
    while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
    if (k == i + 1 || (k < name.size() && std::isalnum(static_cast<unsigned char>(name[k])))) continue;
    std::string c;
    try {
      c = ToString(ArchitectureOfU(std::stoi(name.substr(i + 1, k - i - 1))));
    } catch (const ConfigError& e) {
      throw ConfigError("folder '" + name + "': " + e.what());
    }
    if (!found.empty() && found != c)
      throw ConfigError("folder '" + name + "': names two controllers (" + found + " and " + c + "); say which with --controller");
    found = c;
  }
  return found;
}

std::string ControllerOfConfig(const std::string& value) {
  if (value.size() > 1 && (value[0] == 'u' || value[0] == 'U') &&
      value.find_first_not_of("0123456789", 1) == std::string::npos)
    return ToString(ArchitectureOfU(std::stoi(value.substr(1))));
  return value;
}

GroupLog ReadGroupLog(const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw ConfigError(dir + ": not a folder (expected a group log folder: config.txt, kinematics.txt, dynamics.txt)");
  GroupLog g;
  g.dir = dir;
  g.config = ReadConfig(d / "config.txt", &g.notes);
  const int n = g.config.dof;
  const fs::path kin_path = d / "kinematics.txt", dyn_path = d / "dynamics.txt";
  const Eigen::MatrixXd kin = ReadTable(kin_path, 1 + 2 * n);
  const Eigen::MatrixXd dyn = ReadTable(dyn_path, 1 + 6 * n);
  if (kin.rows() < kMinRows)
    throw ConfigError(kin_path.string() + ": expected at least " + std::to_string(kMinRows) + " rows (" +
                      FormatNumber(kMinRows / g.config.rate) + " s), found " + std::to_string(kin.rows()));
  if (dyn.rows() != kin.rows())
    throw ConfigError(dyn_path.string() + ": expected " + std::to_string(kin.rows()) + " rows (as kinematics.txt), found " +
                      std::to_string(dyn.rows()));
  const double period = 1.0 / g.config.rate;
  for (Eigen::Index r = 1; r < kin.rows(); ++r) {
    const double dt = kin(r, 0) - kin(r - 1, 0);
    if (!(std::abs(dt - period) <= kPeriodTolerance * period)) {
      char b[200];
      std::snprintf(b, sizeof(b), ":%lld: column 1: expected t = %.6f s (%.6g s after the line before, rate %g Hz), found %.6f s",
                    static_cast<long long>(r + 1), kin(r - 1, 0) + period, period, g.config.rate, kin(r, 0));
      throw ConfigError(kin_path.string() + b + (dt <= 0 ? " (time not increasing)" : " (a step off the rate)"));
    }
  }
  for (Eigen::Index r = 0; r < kin.rows(); ++r)
    if (!(std::abs(dyn(r, 0) - kin(r, 0)) <= 1e-6)) {
      char b[160];
      std::snprintf(b, sizeof(b), ":%lld: column 1: expected t = %.6f s (as kinematics.txt), found %.6f s",
                    static_cast<long long>(r + 1), kin(r, 0), dyn(r, 0));
      throw ConfigError(dyn_path.string() + b);
    }
  g.t = kin.col(0);
  g.desired = kin.middleCols(1, n);
  g.feedback = kin.middleCols(1 + n, n);
  Eigen::MatrixXd* blocks[] = {&g.tau_cmd, &g.tau_sum, &g.gravity, &g.model, &g.ext_own, &g.ext_other};
  for (int b = 0; b < 6; ++b) *blocks[b] = dyn.middleCols(1 + b * n, n);
  return g;
}

void WriteGroupLog(const std::string& dir, const GroupLog& g) {
  fs::create_directories(dir);
  const GroupLogConfig& c = g.config;
  const fs::path d(dir);
  {
    std::ostringstream out;
    out << "# A bilateral run in the paper's group's log layout, as s4c writes and reads it (docs/replay.md).\n"
        << "side = " << (c.side == Role::kLeader ? "leader" : "follower") << "\n";
    if (!c.controller.empty()) out << "controller = " << c.controller << "\n";
    out << "dof = " << c.dof << "\n"
        << "rate = " << FormatNumber(c.rate) << "  # Hz\n"
        << "kinematics = " << KinematicsColumns(c.dof) << "  # s, rad\n"
        << "dynamics = " << DynamicsColumns(c.dof) << "  # s, N m\n";
    if (c.kp.size()) out << "kp = " << JoinNumbers(c.kp) << "\n";
    if (c.ki.size()) out << "ki = " << JoinNumbers(c.ki) << "\n";
    if (c.kd.size()) out << "kd = " << JoinNumbers(c.kd) << "\n";
    if (c.limit.size()) out << "limit = " << JoinNumbers(c.limit) << "  # N m\n";
    if (std::isfinite(c.force_gain)) out << "force_gain = " << FormatNumber(c.force_gain) << "\n";
    if (c.sync_pose.size()) out << "sync_pose = " << JoinNumbers(c.sync_pose) << "  # rad\n";
    if (c.sim_seed) out << "sim_seed = " << *c.sim_seed << "  # s4c: the simulated plant's seed\n";
    WriteFileAtomically((d / "config.txt").string(), out.str());
  }
  const auto write = [&](const char* name, std::initializer_list<const Eigen::MatrixXd*> blocks) {
    const std::string path = (d / name).string();
    AtomicFile f(path);
    std::string line;
    for (int r = 0; r < g.rows(); ++r) WriteRow(&f, &line, g.t(r), blocks, r);
    f.Commit();
  };
  write("kinematics.txt", {&g.desired, &g.feedback});
  write("dynamics.txt", {&g.tau_cmd, &g.tau_sum, &g.gravity, &g.model, &g.ext_own, &g.ext_other});
}

namespace {
const ArmSide& LeaderSide(const Bilateral& system) {
  const auto* side = dynamic_cast<const ArmSide*>(&system.leader());
  if (!side)
    throw ConfigError("group log: the leader's controller is not one of the six architectures; its model torque and "
                      "gravity are not known");
  return *side;
}
}  // namespace

GroupLogRecorder::GroupLogRecorder(const Bilateral& system, int rows, GroupLogConfig config)
    : system_(system), leader_(LeaderSide(system)), ws_(system.model(0)) {
  const int n = system.model(0).dof();
  log_ = GroupLog::Sized(rows, n);
  config.side = Role::kLeader;
  config.dof = n;
  log_.config = config;
  zero_.setZero(n);
  g_.setZero(n);
}

void GroupLogRecorder::AfterUpdate(const RunLoop& loop) {
  if (row_ >= log_.rows()) return;
  const ArmState& s = loop.state(0);
  const Message& in = loop.last_received(0);
  const bool heard = in.q.size() == s.q.size();
  const int r = row_++;
  log_.t(r) = s.t;
  log_.feedback.row(r) = s.q.transpose();
  log_.desired.row(r) = (heard ? in.q : s.q).transpose();
  log_.tau_cmd.row(r) = loop.torque(0).transpose();
  log_.tau_sum.row(r) = s.tau_cmd.transpose();
  // libbarrett's gravity compensation stands for g_l(q_l) of the leader's identified model.
  if (InverseDynamics(system_.model(0), system_.parameters(0), ws_, s.q, zero_, zero_, &g_) != Status::kOk) g_.setConstant(0.0);
  log_.gravity.row(r) = g_.transpose();
  log_.model.row(r) = leader_.model_torque().transpose();
  log_.ext_own.row(r) = leader_.tau_ext().transpose();
  log_.ext_other.row(r) = (heard && in.tau_ext.size() == s.q.size() ? in.tau_ext : zero_).transpose();
}

GroupLog GroupLogRecorder::log() const {
  GroupLog g = log_;
  const int n = row_;
  g.t.conservativeResize(n);
  for (Eigen::MatrixXd* m : {&g.desired, &g.feedback, &g.tau_cmd, &g.tau_sum, &g.gravity, &g.model, &g.ext_own, &g.ext_other})
    m->conservativeResize(n, Eigen::NoChange);
  return g;
}

GroupLogConfig GroupLogMeta(const ExperimentConfig& e, const std::string& controller, std::uint64_t seed) {
  GroupLogConfig c;
  c.side = Role::kLeader;
  Architecture a;
  c.controller = TryParseEnum(controller, &a) ? "u" + std::to_string(UNumber(a)) : controller;
  c.dof = static_cast<int>(e.start.size());
  c.kp = e.bilateral.leader.gains.kp;
  c.ki = e.bilateral.leader.gains.ki;
  c.kd = e.bilateral.leader.gains.kd;
  if (e.bilateral.leader.gains.output_limit.allFinite()) c.limit = e.bilateral.leader.gains.output_limit;
  c.force_gain = e.bilateral.leader.force_gain;
  c.sync_pose = e.start;
  c.sim_seed = seed;
  return c;
}

std::string GroupLogFolder(const std::string& name, const std::string& controller) {
  Architecture a;
  if (TryParseEnum(controller, &a)) return name + "_u" + std::to_string(UNumber(a));
  return name + "_" + controller;
}

}  // namespace s4c::scenarios
