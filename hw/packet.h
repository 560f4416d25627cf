#pragma once
// The UDP link's packet: one Message of one arm side, in a fixed-size, versioned, explicitly
// little-endian layout with a CRC-32, and the decoder that decides what a receiving side may
// use.
//
// Layout, version 2 (offsets in bytes; integers little-endian, doubles IEEE 754 binary64 sent as
// their bit pattern, little-endian):
//
//    0  u32  magic "S4CL" (the bytes 'S' '4' 'C' 'L')
//    4  u16  version (2; version 1 had no energy_in and ended at byte 284)
//    6  u8   role of the sender (0 leader, 1 follower)
//    7  u8   joint count n (1..kPacketJoints)
//    8  u8   the sender's Status of this cycle (controller/common.h)
//    9  7    zero
//   16  u64  sequence: one more per cycle of the sender
//   24  f64  sender time [s]
//   32  u64  echo: the sequence of the newest packet the sender has accepted from its peer
//   40  f64  echo: that packet's sender time [s] (the peer's clock)
//   48  f64  echo: how long the sender held that packet before this send [s]
//   56  f64  q[kPacketJoints] [rad]; joints n.. are zero
//  112  f64  dq[kPacketJoints] [rad/s]
//  168  f64  ddq[kPacketJoints] [rad/s^2]
//  224  f64  tau_ext[kPacketJoints] [N m]
//  280  f64  energy_in[kPacketJoints] [J]: the sender's passivity observer's E_in
//            (controller/teleop/passivity.h), cumulative, finite and >= 0; all zero from a
//            sender that does not observe (an empty Message::energy_in)
//  336  u32  CRC-32 (IEEE 802.3, as zlib's crc32) of bytes 0..335
//  340       end: kPacketSize
//
// The echo lets the peer measure the round trip from its own clock: RTT = now - echoed time -
// hold. Every packet is the same size whatever the joint count, so a truncated or padded
// datagram is refused by its size alone.
//
// Real-time safe: encoding and decoding allocate nothing and throw nothing.

#include <s4c/controller/teleop/link.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace s4c::hw {

inline constexpr int kPacketJoints = 7;
inline constexpr std::size_t kPacketSize = 340;
inline constexpr std::uint16_t kPacketVersion = 2;
inline constexpr std::uint32_t kPacketMagic = 0x4C433453u;  // "S4CL" read little-endian

using PacketBytes = std::array<std::uint8_t, kPacketSize>;

enum class PacketRole : std::uint8_t { kLeader = 0, kFollower = 1 };

/// What a packet carries beyond the Message: who sent it, its status, and the echo.
struct PacketHeader {
  PacketRole role = PacketRole::kLeader;
  Status status = Status::kOk;
  std::uint64_t echo_sequence = 0;  ///< 0: nothing accepted from the peer yet
  double echo_time = 0.0;           ///< [s], the peer's clock
  double echo_hold = 0.0;           ///< [s]
};

/// CRC-32 (IEEE 802.3, reflected, initial and final xor 0xFFFFFFFF; crc32("123456789") =
/// 0xCBF43926).
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) noexcept;

/// Writes `m` with `header` into `out`. The message's vectors must have the same size n,
/// 1 <= n <= kPacketJoints (energy_in may also be empty: sent as zeros); returns kBadSize (and
/// writes nothing) otherwise. Real-time safe.
Status EncodePacket(const Message& m, const PacketHeader& header, PacketBytes* out) noexcept;

/// Why the decoder refused a datagram (kAccepted: it did not).
enum class PacketVerdict : std::uint8_t {
  kAccepted = 0,
  kWrongSize,
  kWrongMagic,
  kWrongVersion,
  kBadChecksum,
  kWrongRole,
  kWrongJointCount,
  kBadStatus,     ///< a status byte that names no Status
  kNotFinite,
  kNegativeEnergy,  ///< an E_in below zero: the observer's inputs only grow from zero
  kOldSequence,   ///< a sequence at or below the newest accepted one: late, reordered or repeated
  kCount
};
const char* ToString(PacketVerdict v) noexcept;

/// Decodes what one peer sends: a datagram is accepted only if it is well formed, from the
/// expected role with the expected joint count, finite, with no negative energy, and newer than every packet accepted
/// before, so the newest packet wins and a repeated or reordered one is never applied. Each
/// refusal is counted by its reason. Checks run in the order of PacketVerdict: the checksum
/// comes before the fields it protects, so a packet damaged in transit counts as a checksum
/// failure (or, if the damage hit them, as wrong magic or version), not as whatever its damaged
/// fields say.
class PacketDecoder {
 public:
  PacketDecoder(PacketRole peer_role, int joints) noexcept;

  /// Decodes `size` bytes. On kAccepted fills `m` (vectors of the expected joint count; its
  /// status and echo from the header) and `header`; otherwise leaves them as they were.
  /// Real-time safe.
  PacketVerdict Decode(const std::uint8_t* data, std::size_t size, Message* m, PacketHeader* header) noexcept;

  std::uint64_t count(PacketVerdict v) const noexcept { return counts_[static_cast<int>(v)]; }
  std::uint64_t refused() const noexcept;
  /// The newest accepted sequence; 0 before the first.
  std::uint64_t newest_sequence() const noexcept { return newest_; }
  /// Forgets the sequence history (a peer that restarted counts from 1 again).
  void ResetSequence() noexcept { newest_ = 0; }
  /// While allowed, a well-formed packet at or below the newest sequence is taken as the first
  /// of a restarted peer (counted by restarts()) instead of refused as old. The UDP link allows
  /// it only after the peer has been silent for longer than a reordered packet can be late.
  void set_restart_allowed(bool allowed) noexcept { restart_allowed_ = allowed; }
  std::uint64_t restarts() const noexcept { return restarts_; }

 private:
  PacketRole peer_role_;
  int joints_;
  std::uint64_t newest_ = 0, restarts_ = 0;
  bool restart_allowed_ = false;
  std::array<std::uint64_t, static_cast<int>(PacketVerdict::kCount)> counts_{};
};

}  // namespace s4c::hw
