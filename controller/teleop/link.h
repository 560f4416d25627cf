#pragma once
// What the two arm sides exchange, and the in-process link between them.
//
// The two sides share nothing but Messages, so the same code runs in one process (sim) or two
// (hardware, over UDP). The in-process link models a network: a fixed delay, seeded jitter and
// seeded loss, with a fixed-capacity queue (no allocation after construction).

#include <s4c/controller/common.h>

#include <array>
#include <cstdint>
#include <random>

namespace s4c {

/// One side's state as sent to the other each cycle.
struct Message {
  std::uint64_t sequence = 0;  ///< increases by one per cycle of the sender
  double t = 0.0;              ///< sender's measurement time [s]
  /// The sender's Status this cycle: kFault makes the receiver hold (the sender has latched a
  /// fault and its q and dq are its last finite measurement), kLinkLost says the sender is not
  /// linked (holding, moving to the sync pose or waiting to link).
  Status status = Status::kOk;
  /// The echo, from which the receiver measures the round trip on its own clock without a
  /// shared time base: the newest message the sender has taken from the receiver (its
  /// sequence and its time t, the receiver's clock) and how long the sender held it before
  /// this send (the sender's clock). Round trip = receiver's now - echo_t - echo_hold.
  std::uint64_t echo_sequence = 0;  ///< 0: nothing taken from the receiver yet
  double echo_t = 0.0;              ///< [s]
  double echo_hold = 0.0;           ///< [s]
  JointVector q, dq;           ///< measured [rad, rad/s]
  JointVector ddq;             ///< acceleration estimate [rad/s^2]
  JointVector tau_ext;         ///< the sender's external-torque estimate (raw sign convention of
                               ///< controller/estimation/external_torque.h) [N m]
  /// The passivity observer's E_in at the sender's port per joint: the energy the sender's arm
  /// has put into the channel so far (controller/teleop/passivity.h) [J]. Empty: the sender
  /// does not observe, which the receiver takes as no energy given.
  JointVector energy_in;
};

struct LinkConfig {
  /// Fixed one-way delay [control periods]. The sides update before either sends, so a message
  /// is read one cycle after it was sent at the earliest: 0 and 1 are the same one cycle.
  int delay_cycles = 0;
  int jitter_cycles = 0;       ///< extra delay drawn uniformly from 0..jitter_cycles
  double loss = 0.0;           ///< probability that a message is lost
  std::uint64_t seed = 1;

  /// The `link:` block of a scenario file.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("delay_cycles", &delay_cycles);    // [control periods], one way
    a->Visit("jitter_cycles", &jitter_cycles);  // [control periods], uniform 0..jitter
    a->Visit("loss", &loss);                    // probability, 0 <= loss < 1
    a->Visit("seed", &seed);                    // of the jitter and the loss
  }
  /// Throws FieldError on negative values, loss outside [0, 1), or a delay beyond the queue.
  void Validate() const;
};

/// One direction of an in-process link. Send each cycle; Receive returns the newest message
/// that has arrived by now (or none).
class InProcessChannel {
 public:
  static constexpr int kCapacity = 256;  ///< cycles in flight at most (512 ms at 500 Hz)

  explicit InProcessChannel(const LinkConfig& config);
  /// Queues `m`, sent at cycle `now`. Real-time safe.
  void Send(const Message& m, std::uint64_t now) noexcept;
  /// The newest message delivered by cycle `now`, if any arrived since the last call, into
  /// `out`; returns whether one did. Real-time safe.
  bool Receive(std::uint64_t now, Message* out) noexcept;
  std::uint64_t lost() const noexcept { return lost_; }

 private:
  struct Slot {
    std::uint64_t arrival = 0;
    bool used = false;
    Message message;
  };
  LinkConfig config_;
  std::array<Slot, kCapacity> slots_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t last_delivered_ = 0, lost_ = 0;
  bool delivered_any_ = false;
};

}  // namespace s4c
