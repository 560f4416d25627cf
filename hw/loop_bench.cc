// s4c-loop-bench: how well this machine keeps the 2 ms cycle of a per-arm program. It runs the
// real-time clock (hw/realtime_clock.h) for --duration seconds on a thread set up as the
// per-arm program's (hw/realtime_setup.h; --no-realtime skips SCHED_FIFO), with the cycle of a
// real bilateral pair as its workload, and reports lateness (wake - deadline), work time,
// overruns and skipped cycles; --json writes the summary.
//
// The workload is one RunLoop cycle of the experiments' pair in one process: the 4-DOF
// leader and the 7-DOF follower (wrist locked), each an ArmSide (--controller) with its
// identified parameters (models/ident/), over an in-process link, each arm a FakeArm whose
// forward dynamics (4 substeps) stand in for the hardware backend, the leader moved by a hand
// (BenchHooks) from the upright pose. So the work measured is both sides' controllers plus two
// simulated plants: more than a per-arm program's cycle (one side, a UDP send and receive, the
// drives' bus), an upper bound of the controller's share and no measure of the bus. The
// default is 4c-GC: in this free motion 4c-DC (Cf = 0.5) trips the leader's velocity guard
// within 2 s, and a faulted pair holds and no longer does a controller's work.

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/io/parameter_file.h>
#include <s4c/controller/ident/regressor.h>
#include <s4c/controller/run/fake_arm.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/arm_side.h>
#include <s4c/controller/teleop/link.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/hw/log_queue.h>
#include <s4c/hw/realtime_clock.h>
#include <s4c/hw/realtime_setup.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace s4c::hw {
namespace {

// The installed layout: <prefix>/bin/s4c-loop-bench, <prefix>/share/s4c/models.
std::string DefaultModelsDir() {
  if (const char* env = std::getenv("S4C_MODELS"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "share" / "s4c" / "models").lexically_normal().string();
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}


struct Arm {
  RobotModel model;
  DynamicParameters params;
  std::unique_ptr<FakeArm> plant;
  std::unique_ptr<Controller> side;
};

// The pair's hooks: a hand on the leader before each cycle, the plants stepped after the
// controllers wrote their torques, and what a progress line and the log need after the clock
// ticked. The hand is a spring-damper pulling the leader along a 0.3 rad, 0.3 Hz path on J2
// and J4 (the paper's free-motion frequency, torques of its injection's size: 9 and 3 N m at
// 0.3 rad of error) and holding J1 and J3 at 0; unlike the paper's open-loop torque, which a
// 6.67 s run can afford, it keeps the pair inside its joint limits for any --duration. Its
// values are no model of a person: they only make the controllers work as in free motion.
class BenchHooks final : public LoopHooks {
 public:
  BenchHooks(FakeArm& leader, FakeArm& follower, const RealTimeClock& clock, LogWriter* log)
      : leader_(leader), follower_(follower), clock_(clock), log_(log), tau_(JointVector::Zero(4)) {}
  void BeforeCycle(const RunLoop& loop) override {
    static constexpr double kStiffness[4] = {10.0, 30.0, 10.0, 10.0};  // [N m/rad]
    static constexpr double kDamping[4] = {1.0, 3.0, 1.0, 1.0};        // [N m s/rad]
    const double path = 0.3 * std::sin(2 * M_PI * 0.3 * loop.clock().now());
    const ArmState& s = loop.state(0);
    for (int k = 0; k < 4; ++k) {
      const double ref = (k == 1 || k == 3) ? path : 0.0;
      tau_(k) = s.q.size() == 4 ? kStiffness[k] * (ref - s.q(k)) - kDamping[k] * s.dq(k) : 0.0;
    }
    leader_.SetExternalTorque(tau_);
  }
  void AfterUpdate(const RunLoop&) override {
    leader_.Step();
    follower_.Step();
  }
  void AfterCycle(const RunLoop& loop) override {
    cycles.store(clock_.cycle(), std::memory_order_relaxed);
    overruns.store(clock_.overruns(), std::memory_order_relaxed);
    skipped.store(clock_.skipped(), std::memory_order_relaxed);
    const auto late = static_cast<std::int64_t>(clock_.last_lateness() * 1e9);
    if (late > max_lateness_ns.load(std::memory_order_relaxed)) max_lateness_ns.store(late, std::memory_order_relaxed);
    if (log_) {
      LogRecord r;
      r.count = 11;
      r.values[0] = clock_.now();
      for (int k = 0; k < 4; ++k) {
        r.values[static_cast<std::size_t>(1 + k)] = loop.state(1).q(k);
        r.values[static_cast<std::size_t>(5 + k)] = loop.torque(1)(k);
      }
      r.values[9] = clock_.last_lateness();
      r.values[10] = clock_.last_work();
      log_->Push(r);
    }
  }
  // Read by the main thread for the progress lines.
  std::atomic<std::uint64_t> cycles{0}, overruns{0}, skipped{0};
  std::atomic<std::int64_t> max_lateness_ns{0};

 private:
  FakeArm& leader_;
  FakeArm& follower_;
  const RealTimeClock& clock_;
  LogWriter* log_;
  JointVector tau_;
};

int Main(int argc, char** argv) {
  CLI::App app{"s4c-loop-bench: the real-time clock's lateness and a bilateral pair's work time on this machine"};
  double duration = 60.0;
  bool no_realtime = false;
  std::string json_path, log_path, models_dir = DefaultModelsDir(), architecture = "4c-GC";
  RealTimeConfig rt;
  app.add_option("--duration", duration, "seconds to run")->check(CLI::Range(0.01, 1e6))->capture_default_str();
  app.add_flag("--no-realtime", no_realtime, "do not request SCHED_FIFO (a shared machine)");
  app.add_option("--priority", rt.priority, "SCHED_FIFO priority")->check(CLI::Range(1, 99))->capture_default_str();
  app.add_option("--cpu", rt.cpu, "CPU to pin to (-1: the last allowed)")->capture_default_str();
  app.add_option("--period", rt.period, "control period [s]")->capture_default_str();
  app.add_option("--controller", architecture, "the pair's architecture")->capture_default_str();
  app.add_option("--models", models_dir, "the models/ folder")->capture_default_str();
  app.add_option("--json", json_path, "write the summary as JSON here");
  app.add_option("--log", log_path, "write the follower's q, torque, lateness and work per cycle (CSV) here");
  CLI11_PARSE(app, argc, argv);
  rt.scheduling = !no_realtime;
  rt.Validate();

  // Configure time: the pair, from the data files.
  const char* names[2] = {"leader", "follower"};
  const ArmPlant plants[2] = {
      LoadPlant((fs::path(models_dir) / "scenes" / "teleop_plant.yaml").string(), "leader", 4),
      LoadPlant((fs::path(models_dir) / "scenes" / "teleop_plant.yaml").string(), "follower", 4)};
  std::unique_ptr<Arm> arms[2];
  for (int i = 0; i < 2; ++i) {
    const ArmFile file = LoadArmFile((fs::path(models_dir) / "wam" / (std::string(names[i]) + ".yaml")).string());
    RobotModel model = RobotModel::FromUrdfFile(file.urdf_path, file.chain);
    const ParameterFile ident =
        LoadParameterFile((fs::path(models_dir) / "ident" / (std::string(names[i]) + ".yaml")).string(), model);
    arms[i] = std::make_unique<Arm>(Arm{std::move(model), {}, nullptr, nullptr});
    Arm& a = *arms[i];
    a.params = ident.Parameters(Regressor(a.model, ident.options), Estimate::kOls);
    // From the upright pose, where the paper's free-motion runs start (home, J4 at 3.13 rad,
    // sits 0.03 rad under J4's limit, which the injection's J4 torque would cross).
    a.plant = std::make_unique<FakeArm>(a.model, plants[i], rt.period, JointVector::Zero(a.model.dof()));
    ArmSideConfig side;
    side.role = i == 0 ? Role::kLeader : Role::kFollower;
    side.supervisor = SupervisorConfig::FromModel(a.model);
    a.side = MakeController(architecture, {side.role, a.model, a.params, side, rt.period});
  }
  InProcessLink link(LinkConfig{});
  RealTimeClock clock(rt);
  RunLoop loop({{names[0], arms[0]->plant.get(), arms[0]->side.get()}, {names[1], arms[1]->plant.get(), arms[1]->side.get()}},
               clock, &link);
  std::unique_ptr<LogWriter> log;
  // Before the real-time thread exists: the writer's thread must not inherit its priority.
  if (!log_path.empty())
    log = std::make_unique<LogWriter>(log_path, std::vector<std::string>{"t", "q1", "q2", "q3", "q4", "tau1", "tau2", "tau3",
                                                                         "tau4", "lateness", "work"});
  BenchHooks hooks(*arms[0]->plant, *arms[1]->plant, clock, log.get());
  const auto cycles = static_cast<std::uint64_t>(std::llround(duration / clock.period()));
  const std::string load_before = LoadAverage();
  std::printf("s4c-loop-bench: %llu cycles of %.3f ms (%.0f s), %s pair (leader 4-DOF, follower 7-DOF), "
              "load average %s, %u CPUs\n",
              static_cast<unsigned long long>(cycles), clock.period() * 1e3, duration, architecture.c_str(),
              load_before.c_str(), std::thread::hardware_concurrency());
  std::fflush(stdout);

  RealTimeReport report;
  std::atomic<bool> done{false};
  std::uint64_t faulted = 0;
  std::string first_fault;
  std::thread rt_thread([&] {
    report = RealTimeSetup(rt).Apply(stderr);
    loop.Reset();
    clock.Start();
    for (std::uint64_t k = 0; k < cycles; ++k) loop.Cycle(&hooks);
    faulted = loop.faulted_cycles();
    first_fault = loop.DescribeFirstFault();  // after the loop: it allocates
    done.store(true, std::memory_order_release);
  });
  // Progress every 10 s, from this (ordinary) thread: the loop's thread never prints.
  auto next = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (std::chrono::steady_clock::now() < next) continue;
    next += std::chrono::seconds(10);
    const std::uint64_t c = hooks.cycles.load(std::memory_order_relaxed);
    std::printf("  t = %6.1f s: %llu cycles, %llu overruns, %llu skipped, max lateness %.1f us\n",
                static_cast<double>(c) * clock.period(), static_cast<unsigned long long>(c),
                static_cast<unsigned long long>(hooks.overruns.load(std::memory_order_relaxed)),
                static_cast<unsigned long long>(hooks.skipped.load(std::memory_order_relaxed)),
                static_cast<double>(hooks.max_lateness_ns.load(std::memory_order_relaxed)) * 1e-3);
    std::fflush(stdout);
  }
  rt_thread.join();
  LogWriterReport log_report;
  if (log) log_report = log->Close();

  const RealTimeSummary s = clock.Summary();
  const std::string load_after = LoadAverage();
  std::printf("realtime: %s, memory %s, CPU %d%s\n",
              report.scheduled ? ("SCHED_FIFO " + std::to_string(report.priority)).c_str()
                               : (rt.scheduling ? "SCHED_FIFO refused" : "SCHED_OTHER (--no-realtime)"),
              report.memory_locked ? "locked" : "not locked", report.cpu, report.best_effort() ? " (best-effort)" : "");
  std::printf("%s\n", s.Text().c_str());
  std::printf("controller faults: %llu cycles%s%s; load average at the end %s\n", static_cast<unsigned long long>(faulted),
              faulted ? ", first: " : "", first_fault.c_str(), load_after.c_str());
  if (log)
    std::printf("log: %s, %llu rows, %llu dropped\n", log->path().c_str(),
                static_cast<unsigned long long>(log_report.written), static_cast<unsigned long long>(log_report.dropped));

  if (!json_path.empty()) {
    AtomicFile f(json_path);
    f.Printf(
        "{\"program\": \"s4c-loop-bench\", \"duration\": %.9g, \"controller\": \"%s\", \"scheduling\": \"%s\", "
        "\"priority\": %d, \"memory_locked\": %s, \"cpu\": %d, \"refused\": %zu, \"controller_faulted_cycles\": %llu, "
        "\"load_average_before\": \"%s\", \"load_average_after\": \"%s\", \"cpus\": %u, \"log_dropped\": %llu, "
        "\"clock\": %s}\n",
        duration, architecture.c_str(), report.scheduled ? "SCHED_FIFO" : "SCHED_OTHER", report.priority,
        report.memory_locked ? "true" : "false", report.cpu, report.refused.size(),
        static_cast<unsigned long long>(faulted), load_before.c_str(), load_after.c_str(),
        std::thread::hardware_concurrency(), static_cast<unsigned long long>(log_report.dropped), s.Json().c_str());
    f.Commit();
  }
  return 0;
}

}  // namespace
}  // namespace s4c::hw

int main(int argc, char** argv) {
  try {
    return s4c::hw::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4c-loop-bench: error: %s\n", e.what());
    return 1;
  }
}
