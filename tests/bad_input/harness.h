#pragma once
// Shared by the bad-input probes (bad_input_test.cc) and the YAML fuzz (yaml_fuzz_test.cc):
// a scratch copy of the shipped data to mutate, the loaders as a consumer calls them, and a
// runner that isolates each case in a child process under a time and memory bound, so that a
// hang or a crash is counted as such instead of taking the test program down.

#include <s4c/controller/common.h>
#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/parameter_file.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/hw/deployment.h>
#include <s4c/hw/relay.h>
#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace s4c::testing::bad_input {

namespace fs = std::filesystem;

/// What one case did. kRefused: an s4c::Error (in process) or a non-zero exit (a program);
/// kForeign: another exception escaped a loader (raw yaml-cpp, std::bad_alloc, ...).
enum class Result { kAccepted, kRefused, kForeign, kHang, kCrash };

inline const char* Name(Result r) {
  switch (r) {
    case Result::kAccepted: return "accepted";
    case Result::kRefused: return "refused";
    case Result::kForeign: return "foreign exception";
    case Result::kHang: return "hang";
    case Result::kCrash: return "crash";
  }
  return "?";
}

struct Outcome {
  Result result = Result::kCrash;
  std::string message;  ///< the error text (in process) or the program's stdout and stderr
  int signal = 0;       ///< kCrash: the signal, 0 if the child exited without reporting
  int exit_code = 0;
  double seconds = 0.0;
};

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

namespace detail {
// The child's bounds: alarm() survives execve, so a program is bounded the same way. ASan
// reserves terabytes of address space, so the memory bound is left to the sanitizer there.
inline void BoundChild(double timeout_s, std::size_t memory_bytes) {
  if (!kAddressSanitizer && memory_bytes > 0) {
    rlimit limit{memory_bytes, memory_bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  alarm(static_cast<unsigned>(std::ceil(timeout_s)));
}

inline std::string ReadAll(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) out.append(buf, static_cast<std::size_t>(n));
    else if (n < 0 && errno == EINTR) continue;
    else break;
  }
  return out;
}

inline Outcome Finish(pid_t pid, std::string text, std::chrono::steady_clock::time_point start) {
  Outcome o;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFSIGNALED(status)) {
    o.signal = WTERMSIG(status);
    o.result = o.signal == SIGALRM ? Result::kHang : Result::kCrash;
    o.message = std::move(text);
    return o;
  }
  o.exit_code = WEXITSTATUS(status);
  o.message = std::move(text);
  return o;
}
}  // namespace detail

/// Runs `f` in a child process: accepted if it returns, refused if it throws s4c::Error, foreign
/// for any other exception, hang past `timeout_s`, crash on a signal or an exit without a report.
inline Outcome RunIsolated(const std::function<void()>& f, double timeout_s, std::size_t memory_bytes) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const auto start = std::chrono::steady_clock::now();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    detail::BoundChild(timeout_s, memory_bytes);
    std::string report;
    try {
      f();
      report = "A";
    } catch (const s4c::Error& e) {
      report = std::string("R") + e.what();
    } catch (const std::exception& e) {
      report = std::string("F") + e.what();
    } catch (...) {
      report = "Fan exception not derived from std::exception";
    }
    std::size_t done = 0;
    while (done < report.size()) {
      const ssize_t n = write(fds[1], report.data() + done, report.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    _exit(0);  // no destructors, no leak check: the parent judges what the case did
  }
  close(fds[1]);
  std::string text = detail::ReadAll(fds[0]);
  close(fds[0]);
  Outcome o = detail::Finish(pid, "", start);
  if (o.result == Result::kHang || o.signal != 0) {
    o.message = text;
    return o;
  }
  if (text.empty()) {
    o.result = Result::kCrash;  // exited without a report (exit() or a sanitizer's report)
    o.message = "the child exited with code " + std::to_string(o.exit_code) + " without a report";
    return o;
  }
  o.result = text[0] == 'A' ? Result::kAccepted : text[0] == 'R' ? Result::kRefused : Result::kForeign;
  o.message = text.substr(1);
  return o;
}

/// Runs `program args` with `env` added, under the same bounds; stdout and stderr together.
/// Exit 0: accepted; another exit code: refused; a signal: crash (SIGALRM: hang).
inline Outcome RunProgram(const std::string& program, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env, double timeout_s,
                          std::size_t memory_bytes) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[1]);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    detail::BoundChild(timeout_s, memory_bytes);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  std::string text = detail::ReadAll(fds[0]);
  close(fds[0]);
  Outcome o = detail::Finish(pid, std::move(text), start);
  if (o.signal == 0) o.result = o.exit_code == 0 ? Result::kAccepted : Result::kRefused;
  return o;
}

/// A fresh copy of models/ and scenarios/ to mutate in place, so that the relative paths inside
/// the files (an arm file's URDF, a scene's arm files) resolve to the copies. Removed at the end.
class DataCopy {
 public:
  explicit DataCopy(const std::string& models_dir) {
    std::string pattern = (fs::temp_directory_path() / "s4c_bad_input_XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error("mkdtemp " + pattern);
    root_ = buf.data();
    const fs::path models = fs::path(models_dir);
    fs::copy(models, fs::path(root_) / "models", fs::copy_options::recursive);
    fs::copy(models.parent_path() / "scenarios", fs::path(root_) / "scenarios", fs::copy_options::recursive);
    fs::create_directories(fs::path(root_) / "out");
  }
  ~DataCopy() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  DataCopy(const DataCopy&) = delete;
  DataCopy& operator=(const DataCopy&) = delete;

  const std::string& root() const { return root_; }
  std::string Path(const std::string& rel) const { return (fs::path(root_) / rel).string(); }
  /// The data folder's environment for the loaders and the program (s4c::scenarios::DataDir).
  std::vector<std::pair<std::string, std::string>> Env() const {
    return {{"S4C_DATA", root_}, {"S4C_MODELS", Path("models")}};
  }

 private:
  std::string root_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

/// The arm file whose model a file of `rel` (a URDF, an identified-parameter file) belongs to.
inline std::string ArmFileFor(const std::string& rel) {
  const std::string name = fs::path(rel).stem().string();
  if (name.rfind("leader_haptic", 0) == 0) return "models/wam/leader_haptic.yaml";
  if (name.rfind("follower", 0) == 0) return "models/wam/follower.yaml";
  return "models/wam/leader.yaml";
}

/// The loaders by name, each called as the program that reads such a file calls it:
///   arm: LoadArmFile, then the model it names (what every consumer does next);
///   urdf: the model of the URDF through its arm file; plant: both arms' blocks;
///   scene, scenario, door, claims, deploy; params: against the model of its arm;
///   params-ols: that, then its OLS model, as a scenario with `estimate: ols` builds its
///   controllers (a non-physical OLS value loads, for the feasible estimate, and refuses there);
///   relay: as s4c-relay reads --config (the relay file's struct, then its Validate).
inline const std::vector<std::string>& LoaderNames() {
  static const std::vector<std::string> names{"arm", "urdf", "plant", "scene", "scenario", "door",
                                               "claims", "params", "params-ols", "deploy", "relay"};
  return names;
}

inline void Load(const std::string& loader, const std::string& path, const DataCopy& data) {
  if (loader == "arm") {
    const ArmFile arm = LoadArmFile(path);
    RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
  } else if (loader == "urdf") {
    const ArmFile arm = LoadArmFile(data.Path(ArmFileFor(path)));
    RobotModel::FromUrdfFile(path, arm.chain);
  } else if (loader == "plant") {
    LoadPlant(path, "leader", 4);
    LoadPlant(path, "follower", 4);
  } else if (loader == "scene") {
    scenarios::LoadScene(path);
  } else if (loader == "scenario") {
    scenarios::LoadExperiment(path);
  } else if (loader == "door") {
    scenarios::LoadDoorStudy(path);
  } else if (loader == "claims") {
    scenarios::LoadPaperClaims(path);
  } else if (loader == "params" || loader == "params-ols") {
    const ArmFile arm = LoadArmFile(data.Path(ArmFileFor(path)));
    const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
    const ParameterFile file = LoadParameterFile(path, model);
    if (loader == "params-ols") file.Parameters(Regressor(model, file.options), Estimate::kOls);
  } else if (loader == "deploy") {
    hw::LoadDeployment(path);
  } else if (loader == "relay") {
    hw::RelayConfig config;
    yaml::Document doc = yaml::Document::Open(path, "relay file");
    doc.Read(&config);
    doc.Validate([&] { config.Validate(); });
  } else {
    throw std::invalid_argument("no loader named '" + loader + "'");
  }
}

/// The loader of a shipped file, by where it lives (the fuzz's dispatch).
inline std::string LoaderFor(const std::string& rel) {
  const fs::path p(rel);
  const std::string dir = p.parent_path().filename().string();
  const std::string name = p.filename().string();
  if (p.extension() == ".urdf") return "urdf";
  if (dir == "wam") return "arm";
  if (dir == "ident") return "params";
  if (dir == "deploy") return "deploy";
  if (dir == "scenes") return name.find("_plant") != std::string::npos ? "plant" : "scene";
  if (name == "paper_claims.yaml") return "claims";
  if (name == "door.yaml") return "door";
  if (dir == "scenarios") return "scenario";
  return "";
}

}  // namespace s4c::testing::bad_input
