// The `s4c-arm` command line, shared by every build of the per-arm program (each plugs in its
// backends). The main thread parses, builds, prints the start line and then only watches:
// progress lines from the real-time thread's atomics, and the stop flag the signal handler sets.

#include <s4c/hw/arm_program.h>
#include <s4c/hw/cli_flags.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

namespace s4c::hw {

namespace {

// Lock-free, so setting it from a signal handler is safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");

extern "C" void OnStopSignal(int) { g_stop.store(true, std::memory_order_relaxed); }

}  // namespace

int ArmMain(int argc, char** argv, const std::vector<std::pair<std::string, ArmBackendFactory>>& backends,
            const std::function<int(const std::vector<std::string>&)>& score) {
  CLI::App app{
      "s4c-arm: one side (leader or follower) of the bilateral teleoperator, run from a deployment file, over UDP to the "
      "other side's process. The same controller as the lockstep sim, on a real-time loop of absolute deadlines; "
      "SIGINT or SIGTERM stops it cleanly and prints the summary (also written to <log>/summary.json)."};
  std::string file, backend, local, peer, log, architecture;
  double duration = -1;
  bool link_now = false, progress = true;
  std::string names;
  for (const auto& b : backends) names += (names.empty() ? "" : ", ") + b.first;
  app.add_option("--deployment,-d", file, "deployment file (YAML: role, arm, controller, link, realtime, backend, ...)");
  app.add_option("--backend", backend, "what drives the arm, overriding the file's `backend`: " + names);
  app.add_option("--architecture", architecture, "controller, overriding controller.architecture (2c-GC, 4c-DC, ...)");
  app.add_option("--duration", duration, "seconds to run, overriding the file's; 0: until SIGINT / SIGTERM");
  app.add_option("--local", local, "address:port to bind, overriding link.local (port 0: any free one)");
  app.add_option("--peer", peer, "the other side's address:port, overriding link.peer");
  app.add_option("--log", log, "output folder (side.csv, summary.json), overriding the file's `log`");
  app.add_flag("--link-now", link_now, "ask to link at start (for controller.link_policy.relink: request)");
  app.add_flag("!--no-progress", progress, "no progress lines on stderr");
  std::vector<std::string> score_dirs;
  CLI::App* score_cmd = nullptr;
  if (score) {
    score_cmd = app.add_subcommand("score", "metrics of a run from its logs: tracking NRMSE, leader impedance (free "
                                            "motion), force tracking and Z11 (hard contact), by the lockstep's scoring");
    score_cmd->add_option("args", score_dirs, "SCENARIO LEADER_LOG_DIR [FOLLOWER_LOG_DIR]: the scenario file the leader ran, its log folder, the follower's")->required()->expected(2, 3);
  }
  CheckNumericFlags(app);
  RefuseEmptyPaths(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (score_cmd && score_cmd->parsed()) return score(score_dirs);
    // First: a signal while the arm and the world are being built stops the run before it starts.
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (file.empty()) {
      std::fprintf(stderr, "s4c-arm: --deployment FILE is required (see --help)\n");
      return 2;
    }
    Deployment d = LoadDeployment(file);
    if (!backend.empty()) d.backend = backend;
    if (duration >= 0) d.duration = duration;
    if (!local.empty()) {
      CheckAddress(local, &local, "--local");
      d.link.local = local;
    }
    if (!peer.empty()) {
      CheckAddress(peer, &peer, "--peer");
      d.link.peer = peer;
    }
    if (!log.empty()) d.log = log;
    if (!architecture.empty()) {
      d.controller.architecture = architecture;
      d.Validate();
    }
    const ArmBackendFactory* factory = nullptr;
    for (const auto& b : backends)
      if (b.first == d.backend) factory = &b.second;
    if (!factory) {
      std::fprintf(stderr, "s4c-arm: backend '%s' is not in this program; it offers: %s\n", d.backend.c_str(), names.empty() ? "none" : names.c_str());
      return 2;
    }
    ArmProgram program(d, *factory);
    if (link_now) program.RequestLink();
    std::printf("s4c-arm: %s\n", program.StartLine().c_str());
    std::fflush(stdout);

    if (g_stop.load(std::memory_order_relaxed)) program.Stop();
    program.Start();
    const double period = d.realtime.period;
    auto next = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!program.done()) {
      if (g_stop.load(std::memory_order_relaxed)) program.Stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!progress || std::chrono::steady_clock::now() < next) continue;
      next += std::chrono::seconds(2);
      const ArmProgress p = program.Progress();
      std::fprintf(stderr, "s4c-arm %s: t = %7.1f s, %s (coupling %.2f), rtt %s, max lateness %.0f us, %llu overruns%s\n",
                   d.role.c_str(), static_cast<double>(p.cycles) * period, ToString(p.state), p.coupling,
                   p.rtt >= 0 ? (std::to_string(static_cast<int>(std::lround(p.rtt * 1e6))) + " us").c_str() : "-",
                   p.max_lateness * 1e6, static_cast<unsigned long long>(p.overruns), p.faulted ? ", FAULTED" : "");
    }
    const ArmRunSummary s = program.Finish();
    std::printf("%s\n", s.Text().c_str());
    if (!d.log.empty()) std::printf("summary: %s/%s\n", d.log.c_str(), kSummaryFile);
    // 4: the arm ended the run (Shift-idle, E-stop), whatever the loop saw in its last cycles.
    if (!s.arm_event.empty()) return 4;
    return s.faulted_cycles > 0 ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4c-arm: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace s4c::hw
