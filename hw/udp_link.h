#pragma once
// One arm side's end of the bilateral link between two processes: its messages go out as
// packets (hw/packet.h) over UDP to the peer, and what arrives is decoded, refused by reason or
// taken, newest first. It implements the Link seam for the side it runs, so the run loop of a
// per-arm process drives it as the lockstep sim drives the in-process link.
//
// Each outgoing packet echoes the newest packet accepted from the peer and how long it was held,
// so the side measures the round trip on its own monotonic clock: the time since it sent the
// echoed sequence, minus the peer's hold. The echo reaches the arm side in the Message (its
// echo_t is the arm side's own time of the echoed message), which measures the round trip the
// link policy judges (controller/teleop/link_life.h); the link's own figure is the transport's.
// The Message's status travels in the packet's status byte.
//
// A peer that restarts numbers its packets from 1 again: after `restart_silence` without an
// accepted packet, a well-formed packet with a lower sequence is taken as the restarted peer's
// first (counted by decoder().restarts()); before that it is refused as old, as a late
// duplicate is.
//
// Real-time safe after construction: the socket is non-blocking, Send and Receive allocate
// nothing and throw nothing; a failed send is counted, not raised.

#include <s4c/controller/run/link.h>
#include <s4c/hw/packet.h>

#include <array>
#include <cstdint>
#include <string>

namespace s4c::hw {

struct UdpLinkConfig {
  PacketRole role = PacketRole::kLeader;  ///< this side
  int joints = 4;
  std::string local = "0.0.0.0:0";        ///< address:port to bind; port 0 picks a free one
  std::string peer;                       ///< address:port of the other side (SetPeer may set it later)
  double restart_silence = 0.2;           ///< [s] of silence after which a lower sequence is a restart
};

class UdpLink final : public Link {
 public:
  /// Binds the socket. Throws ConfigError naming the address on a malformed address, a joint
  /// count outside 1..kPacketJoints, or a socket that cannot be bound.
  explicit UdpLink(const UdpLinkConfig& config);
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  /// The peer's address:port. Throws ConfigError on a malformed one. Not real-time.
  void SetPeer(const std::string& peer);
  /// The port the socket is bound to.
  int local_port() const noexcept { return local_port_; }

  /// Sends this side's message with `status` in place of m.status. Real-time safe.
  void SendWithStatus(const Message& m, Status status) noexcept;
  /// Sends this side's message (`from` must be this side: 0 leader, 1 follower; otherwise
  /// nothing is sent), its status with it. Real-time safe.
  void Send(int from, const Message& m, std::uint64_t now) noexcept override;
  /// Drains the socket; the newest accepted packet since the last call, if any, into `out`.
  bool Receive(int to, std::uint64_t now, Message* out) noexcept override;

  const PacketDecoder& decoder() const noexcept { return decoder_; }
  /// The peer's status in its newest accepted packet.
  Status peer_status() const noexcept { return peer_status_; }
  /// The last round trip measured [s]; negative before the first.
  double round_trip() const noexcept { return round_trip_; }
  std::uint64_t sent() const noexcept { return sent_; }
  std::uint64_t send_errors() const noexcept { return send_errors_; }

 private:
  int side() const noexcept { return role_ == PacketRole::kLeader ? 0 : 1; }

  PacketRole role_;
  int joints_;
  double restart_silence_;
  int fd_ = -1;
  int local_port_ = 0;
  bool has_peer_ = false;
  std::array<std::uint8_t, 16> peer_{};  // sockaddr_in, kept opaque here
  PacketDecoder decoder_;
  PacketBytes out_{};
  std::array<std::uint8_t, kPacketSize + 64> in_{};
  // Round trip: the monotonic send time of recent sequences, and the newest packet accepted.
  static constexpr int kHistory = 256;
  std::array<std::uint64_t, kHistory> sent_sequence_{};
  std::array<double, kHistory> sent_at_{};
  std::uint64_t sequence_ = 0, sent_ = 0, send_errors_ = 0;
  std::uint64_t echo_sequence_ = 0;
  double echo_time_ = 0.0, echo_received_at_ = 0.0, round_trip_ = -1.0;
  Status peer_status_ = Status::kOk;
  double accepted_at_ = 0.0;
  bool accepted_any_ = false;
  Message newest_;
  bool fresh_ = false;
};

/// Monotonic clock [s] (CLOCK_MONOTONIC). Real-time safe (no system call on Linux's vDSO).
double MonotonicSeconds() noexcept;

}  // namespace s4c::hw
