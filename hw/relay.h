#pragma once
// The network impairment relay between the two arm processes: one UDP socket faces each arm;
// what the leader sends to the leader-side socket leaves from the follower-side socket to the
// follower, and what the follower sends to the follower-side socket leaves from the leader-side
// socket to the leader, each direction through its own Impairment (hw/impairment.h).
//
// So each arm's UdpLink takes the relay's socket facing it as its peer: the leader's peer is
// `leader_listen`, the follower's `follower_listen`. Each arm sees every packet come from the
// relay's socket facing it, which is the address it sends to. An arm's own address may be given
// (`leader`, `follower`) or left empty: then the first datagram arriving on the socket facing
// that arm names it, so arms that bind port 0 work too. Datagrams from any other address are
// strangers: counted, dropped. A datagram due for an arm whose address is not known yet is
// counted as unaddressed and dropped.
//
// The loop (Run) waits in ppoll() on both sockets with a timeout to the next due datagram
// (nanosecond resolution, the thread's timer slack set to 1 us), at most kMaxWait, so that a
// stop request is seen within it. Run allocates nothing after it starts.

#include <s4c/hw/impairment.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace s4c::hw {

struct RelayConfig {
  std::string leader_listen = "127.0.0.1:0";    ///< the relay's socket facing the leader; port 0: a free one
  std::string follower_listen = "127.0.0.1:0";  ///< the relay's socket facing the follower
  std::string leader;                           ///< the leader arm's address:port; empty: learnt
  std::string follower;                         ///< the follower arm's address:port; empty: learnt
  ImpairmentConfig to_follower;                 ///< leader -> follower (generator stream 0)
  ImpairmentConfig to_leader;                   ///< follower -> leader (generator stream 1)

  /// A relay file: the addresses, and `impairment:` for both directions with per-direction
  /// overrides under `impairment.to_follower` and `impairment.to_leader`.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("leader_listen", &leader_listen);
    a->Visit("follower_listen", &follower_listen);
    a->Visit("leader", &leader);
    a->Visit("follower", &follower);
    a->VisitShared("impairment", {"to_follower", "to_leader"}, {&to_follower, &to_leader});
  }
  /// Throws FieldError ("relay: to_leader: loss: ...") on a bad impairment.
  void Validate() const;
};

/// What one side of the relay saw besides the impairment's own counters.
struct RelaySideCounters {
  std::uint64_t strangers = 0;    ///< datagrams on this side's socket from another address than its arm's
  std::uint64_t unaddressed = 0;  ///< datagrams due for this side's arm before its address was known
  std::uint64_t send_errors = 0;  ///< sendto to this side's arm that failed or was short
};

class Relay {
 public:
  static constexpr double kMaxWait = 0.01;  ///< [s] longest ppoll wait: how soon a stop is seen

  /// Validates `config` and binds both sockets. Throws ConfigError naming the address on a
  /// malformed one or a socket that cannot be bound.
  explicit Relay(const RelayConfig& config);
  ~Relay();
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  int leader_port() const noexcept { return leader_.port; }
  int follower_port() const noexcept { return follower_.port; }
  /// The bound sockets' address:port, the port picked if 0 was asked for.
  const std::string& leader_listen() const noexcept { return leader_.listen; }
  const std::string& follower_listen() const noexcept { return follower_.listen; }
  /// "s4c-relay: leader-side 127.0.0.1:41234 follower-side 127.0.0.1:41235": the bound sockets.
  std::string PortsLine() const;

  /// Relays until `stop` is true or `duration` [s] has passed (<= 0: no limit). What is still
  /// queued then stays queued (Impairment::queued). Call from one thread; read the counters
  /// after it returns.
  void Run(const std::atomic<bool>& stop, double duration) noexcept;

  const Impairment& to_follower() const noexcept { return to_follower_; }
  const Impairment& to_leader() const noexcept { return to_leader_; }
  const RelaySideCounters& leader_side() const noexcept { return leader_.counters; }
  const RelaySideCounters& follower_side() const noexcept { return follower_.counters; }
  const RelayConfig& config() const noexcept { return config_; }

 private:
  struct Side {
    int fd = -1;
    int port = 0;
    std::string listen;                   // as bound, with the port picked
    bool has_arm = false;                 // the arm's address is known
    std::array<std::uint8_t, 16> arm{};  // its sockaddr_in, kept opaque here
    RelaySideCounters counters;
  };
  void Bind(Side* side, const std::string& listen, const std::string& arm, const char* what);
  void Drain(Side* from, Impairment* into, double now) noexcept;
  void Flush(Impairment* from, Side* to, double now) noexcept;

  RelayConfig config_;
  Impairment to_follower_, to_leader_;
  Side leader_, follower_;
  std::array<std::uint8_t, kMaxDatagram> in_{};
  Datagram out_;
};

}  // namespace s4c::hw
