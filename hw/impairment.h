#pragma once
// The network impairment of one direction of the relay (hw/relay.h): what happens to each
// datagram between the arm that sent it and the arm that receives it. It stands in for the
// kernel's network emulation (netem), which the project's machines do not have. Separate from
// the sockets, so that its decisions are tested on their own.
//
// What happens to a datagram offered at time t [s], decided in this order from the direction's
// own seeded generator (std::mt19937_64):
//   1. lost with probability `loss`: nothing else is drawn, nothing is queued;
//   2. corrupted with probability `corrupt`: k bits, k uniform in 1..corrupt_bits, at k distinct
//      positions drawn uniformly over the whole datagram, are flipped. The size never changes
//      (no truncation, no padding), so the damage is the kind a checksum has to catch;
//   3. its delay: `delay` plus a jitter drawn uniformly from [0, jitter). Jitter alone never
//      reorders: a datagram is not due before the one offered before it (which is still within
//      [delay, delay + jitter) of its own offer, since that one was offered earlier);
//   4. held back with probability `reorder`: `reorder_delay` more, outside the order of step 3,
//      so that the datagrams after it overtake it;
//   5. duplicated with probability `duplicate`: a second, identical copy (after step 2's damage,
//      if any) is queued due at the same time, right behind the first.
// The datagrams wait in a fixed-capacity queue (kCapacity, preallocated); a copy that finds it
// full is dropped and counted as overflow. Datagrams come out earliest due first, and in the
// order they were queued among those due at the same time.
//
// Real-time safe after construction: Offer and Pop allocate nothing and throw nothing.

#include <s4c/controller/common.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace s4c::hw {

struct ImpairmentConfig {
  double delay = 0.0;           ///< fixed one-way delay [s]
  double jitter = 0.0;          ///< extra delay, uniform in [0, jitter) [s]
  double loss = 0.0;            ///< probability a datagram is dropped
  double duplicate = 0.0;       ///< probability a datagram is sent twice
  double reorder = 0.0;         ///< probability a datagram is held back by reorder_delay
  double reorder_delay = 0.01;  ///< [s]
  double corrupt = 0.0;         ///< probability a datagram has bits flipped
  int corrupt_bits = 4;         ///< at most this many bits flipped per corrupted datagram
  std::uint64_t seed = 1;       ///< with the direction's stream number (Impairment) seeds its generator

  /// One direction's block of a relay file (or the block shared by both).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("delay", &delay);                  // [s], one way
    a->Visit("jitter", &jitter);                // [s], uniform in [0, jitter)
    a->Visit("loss", &loss);                    // probability
    a->Visit("duplicate", &duplicate);          // probability
    a->Visit("reorder", &reorder);              // probability
    a->Visit("reorder_delay", &reorder_delay);  // [s], how long a reordered datagram is held back
    a->Visit("corrupt", &corrupt);              // probability
    a->Visit("corrupt_bits", &corrupt_bits);    // 1..kMaxCorruptBits
    a->Visit("seed", &seed);
  }
  /// Throws FieldError, its name prefixed by `where` ("relay: to_leader"), on a negative or
  /// non-finite time, a delay + jitter + reorder_delay beyond kMaxDelay, a probability outside
  /// [0, 1] (loss: [0, 1)), or corrupt_bits outside 1..kMaxCorruptBits.
  void Validate(const std::string& where) const;
};

/// What happened to the datagrams of one direction since construction. Each offered datagram is
/// received; it is then lost, or it and its duplicate (if any) are each forwarded, dropped as
/// overflow, or still queued. So received = lost + (forwarded + overflow + queued - duplicated).
struct ImpairmentCounters {
  std::uint64_t received = 0;    ///< datagrams offered
  std::uint64_t forwarded = 0;   ///< copies taken out of the queue (Pop), duplicates included
  std::uint64_t lost = 0;        ///< dropped by `loss`
  std::uint64_t duplicated = 0;  ///< extra copies made by `duplicate`
  std::uint64_t reordered = 0;   ///< datagrams held back by `reorder` (whether or not one overtook them)
  std::uint64_t corrupted = 0;   ///< datagrams whose bits were flipped
  std::uint64_t overflow = 0;    ///< copies dropped because the queue was full
  std::uint64_t oversize = 0;    ///< datagrams longer than kMaxDatagram, dropped (and not received)
};

/// What Offer decided for one datagram (for tests and traces).
struct ImpairmentDecision {
  bool lost = false;
  int flipped_bits = 0;  ///< 0: not corrupted
  double due = 0.0;      ///< when it leaves [s] (meaningless if lost)
  bool reordered = false;
  bool duplicated = false;
  bool operator==(const ImpairmentDecision& o) const noexcept {
    return lost == o.lost && flipped_bits == o.flipped_bits && due == o.due && reordered == o.reordered &&
           duplicated == o.duplicated;
  }
};

inline constexpr std::size_t kMaxDatagram = 2048;  ///< bytes; the link's packets are 340
inline constexpr int kMaxCorruptBits = 64;
inline constexpr double kMaxDelay = 10.0;  ///< [s], delay + jitter + reorder_delay

/// One datagram in flight, or on its way out.
struct Datagram {
  double due = 0.0;      ///< [s]
  double offered = 0.0;  ///< [s]
  std::size_t size = 0;
  std::array<std::uint8_t, kMaxDatagram> bytes{};
};

/// One direction's impairment. `stream` tells the directions apart: the generator is seeded
/// with std::seed_seq{seed, stream}, so that the two directions of a relay given the same seed
/// still decide independently (the relay uses stream 0 from leader to follower, 1 back).
class Impairment {
 public:
  static constexpr int kCapacity = 1024;  ///< copies in flight at most (2 s of 500 Hz packets)

  /// Validates `config` (FieldError prefixed by `where`) and preallocates the queue.
  Impairment(const ImpairmentConfig& config, std::uint64_t stream, const std::string& where = "impairment");

  /// Takes one datagram of `size` bytes offered at `now` [s] and decides its fate. Real-time
  /// safe.
  ImpairmentDecision Offer(const std::uint8_t* data, std::size_t size, double now) noexcept;
  /// The earliest due time in the queue [s]; +infinity if it is empty.
  double NextDue() const noexcept;
  /// Takes the next copy due by `now` out of the queue into `out`; false if none is due.
  /// Real-time safe.
  bool Pop(double now, Datagram* out) noexcept;

  int queued() const noexcept { return static_cast<int>(heap_.size()); }
  const ImpairmentCounters& counters() const noexcept { return counters_; }
  const ImpairmentConfig& config() const noexcept { return config_; }

 private:
  struct Key {
    double due;
    std::uint64_t order;  // queueing order: ties leave first in, first out
    int slot;
  };
  bool Queue(const Datagram& d) noexcept;

  ImpairmentConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<Datagram> slots_;  // kCapacity, allocated once
  std::vector<int> free_;        // free slot indices, a stack
  std::vector<Key> heap_;        // min-heap on (due, order), capacity reserved
  Datagram scratch_;
  std::uint64_t order_ = 0;
  double last_due_ = -1.0e300;  // the due time of the last datagram not held back
  ImpairmentCounters counters_;
};

}  // namespace s4c::hw
