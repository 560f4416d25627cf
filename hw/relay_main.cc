// s4c-relay: the network impairment relay between two arm processes (hw/relay.h,
// docs/relay.md). Links neither MuJoCo nor OSMesa.

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/hw/address.h>
#include <s4c/hw/cli_flags.h>
#include <s4c/hw/relay.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <tuple>

namespace s4c::hw {
namespace {

using nlohmann::json;

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler sets it");

extern "C" void OnSignal(int) { g_stop.store(true); }

json Counters(const Impairment& d, const RelaySideCounters& to) {
  const ImpairmentCounters& c = d.counters();
  return json{{"received", c.received},     {"forwarded", c.forwarded},       {"lost", c.lost},
              {"duplicated", c.duplicated}, {"reordered", c.reordered},       {"corrupted", c.corrupted},
              {"overflow", c.overflow},     {"oversize", c.oversize},         {"queued", d.queued()},
              {"unaddressed", to.unaddressed}, {"send_errors", to.send_errors}};
}

json Settings(const ImpairmentConfig& c) {
  return json{{"delay_s", c.delay},       {"jitter_s", c.jitter},   {"loss", c.loss},
              {"duplicate", c.duplicate}, {"reorder", c.reorder},   {"reorder_delay_s", c.reorder_delay},
              {"corrupt", c.corrupt},     {"corrupt_bits", c.corrupt_bits}, {"seed", c.seed}};
}

void PrintDirection(const char* name, const Impairment& d, const RelaySideCounters& to) {
  const ImpairmentCounters& c = d.counters();
  std::printf("s4c-relay: %s received %llu forwarded %llu lost %llu duplicated %llu reordered %llu corrupted %llu "
              "overflow %llu oversize %llu queued %d unaddressed %llu send_errors %llu\n",
              name, static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.forwarded),
              static_cast<unsigned long long>(c.lost), static_cast<unsigned long long>(c.duplicated),
              static_cast<unsigned long long>(c.reordered), static_cast<unsigned long long>(c.corrupted),
              static_cast<unsigned long long>(c.overflow), static_cast<unsigned long long>(c.oversize), d.queued(),
              static_cast<unsigned long long>(to.unaddressed), static_cast<unsigned long long>(to.send_errors));
}

int Main(int argc, char** argv) {
  CLI::App app(
      "s4c-relay: relays the UDP link between the leader and the follower arm processes, impairing each "
      "direction (delay, jitter, loss, duplication, reordering, corruption) where the kernel's netem is not "
      "available.\n"
      "Each arm's link takes the relay's socket facing it as its peer (leader: --leader-listen, follower: "
      "--follower-listen). An arm whose address is not given is learnt from its first datagram.\n"
      "Order: the defaults, then --config, then the flags (which set both directions). See docs/relay.md.");
  RelayConfig config;
  std::string config_file, summary_file, ports_file;
  std::optional<std::string> leader_listen, follower_listen, leader, follower;
  std::optional<double> delay_ms, jitter_ms, loss, duplicate, reorder, reorder_delay_ms, corrupt;
  std::optional<int> corrupt_bits;
  std::optional<std::uint64_t> seed;
  double duration = 0.0;
  app.add_option("--leader-listen", leader_listen, "address:port of the socket facing the leader (default 127.0.0.1:0)");
  app.add_option("--follower-listen", follower_listen, "address:port of the socket facing the follower (default 127.0.0.1:0)");
  app.add_option("--leader", leader, "the leader arm's address:port (default: learnt from its first datagram)");
  app.add_option("--follower", follower, "the follower arm's address:port (default: learnt from its first datagram)");
  app.add_option("--delay", delay_ms, "[ms] fixed one-way delay, both directions");
  app.add_option("--jitter", jitter_ms, "[ms] extra delay, uniform in [0, jitter); jitter alone never reorders");
  app.add_option("--loss", loss, "probability a datagram is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--duplicate", duplicate, "probability a datagram is sent twice")->check(CLI::Range(0.0, 1.0));
  app.add_option("--reorder", reorder, "probability a datagram is held back by --reorder-delay")->check(CLI::Range(0.0, 1.0));
  app.add_option("--reorder-delay", reorder_delay_ms, "[ms] how long a reordered datagram is held back (default 10)");
  app.add_option("--corrupt", corrupt, "probability a datagram has 1..--corrupt-bits distinct bits flipped")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--corrupt-bits", corrupt_bits, "most bits flipped in a corrupted datagram (default 4)");
  app.add_option("--seed", seed, "seed of both directions' generators (each direction has its own stream; default 1)")
      ->type_name("UINT64");
  app.add_option("--config", config_file, "relay file (YAML): addresses, and `impairment:` with per-direction "
                                          "overrides under to_follower: and to_leader:")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration, "[s] stop after this long (default: until SIGINT or SIGTERM)");
  app.add_option("--summary", summary_file, "write the settings and counters as JSON here on exit");
  app.add_option("--ports-file", ports_file, "write the line naming the bound sockets here once bound");
  CheckNumericFlags(app);
  RefuseEmptyPaths(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (!config_file.empty()) {
      yaml::Document doc = yaml::Document::Open(config_file, "relay file");
      doc.Read(&config);
      doc.Validate([&] { config.Validate(); });
    }
    // Each address flag checked under its own name (Relay's Validate would name the file's key).
    for (const auto& [flag, value, field] : {std::tuple{"--leader-listen", &leader_listen, &config.leader_listen},
                                             std::tuple{"--follower-listen", &follower_listen, &config.follower_listen},
                                             std::tuple{"--leader", &leader, &config.leader},
                                             std::tuple{"--follower", &follower, &config.follower}})
      if (*value) {
        const bool learnt = field == &config.leader || field == &config.follower;  // empty: learnt
        if (!(learnt && (*value)->empty())) ParseIpv4Address(**value, flag);
        *field = **value;
      }
    for (ImpairmentConfig* c : {&config.to_follower, &config.to_leader}) {
      if (delay_ms) c->delay = *delay_ms * 1e-3;
      if (jitter_ms) c->jitter = *jitter_ms * 1e-3;
      if (reorder_delay_ms) c->reorder_delay = *reorder_delay_ms * 1e-3;
      if (loss) c->loss = *loss;
      if (duplicate) c->duplicate = *duplicate;
      if (reorder) c->reorder = *reorder;
      if (corrupt) c->corrupt = *corrupt;
      if (corrupt_bits) c->corrupt_bits = *corrupt_bits;
      if (seed) c->seed = *seed;
    }
    if (!(duration >= 0) || !std::isfinite(duration))  // nan or -1 would run until a signal, as 0 does
      throw ConfigError("--duration: expected a finite value >= 0 s (0: until a signal), found " + FormatNumber(duration));
    Relay relay(config);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const std::string ports = relay.PortsLine();
    std::printf("%s\n", ports.c_str());
    std::fflush(stdout);
    if (!ports_file.empty()) WriteFileAtomically(ports_file, ports + "\n");
    relay.Run(g_stop, duration);
    PrintDirection("to_follower", relay.to_follower(), relay.follower_side());
    PrintDirection("to_leader", relay.to_leader(), relay.leader_side());
    std::printf("s4c-relay: strangers on the leader side %llu, on the follower side %llu\n",
                static_cast<unsigned long long>(relay.leader_side().strangers),
                static_cast<unsigned long long>(relay.follower_side().strangers));
    if (!summary_file.empty()) {
      json j{{"leader_side", relay.leader_listen()},
             {"follower_side", relay.follower_listen()},
             {"to_follower", {{"settings", Settings(relay.config().to_follower)},
                              {"counters", Counters(relay.to_follower(), relay.follower_side())}}},
             {"to_leader", {{"settings", Settings(relay.config().to_leader)},
                            {"counters", Counters(relay.to_leader(), relay.leader_side())}}},
             {"strangers", {{"leader_side", relay.leader_side().strangers},
                            {"follower_side", relay.follower_side().strangers}}}};
      WriteFileAtomically(summary_file, j.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4c-relay: error: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace s4c::hw

int main(int argc, char** argv) { return s4c::hw::Main(argc, argv); }
