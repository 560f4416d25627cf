#pragma once
// The link seam: how the messages of the two arm sides travel. Side 0 is the leader, side 1 the
// follower. The in-process link below models a network inside one process (lockstep sim); the
// deployment's UDP link implements the same interface between two processes.

#include <s4c/controller/teleop/link.h>

#include <cstdint>

namespace s4c {

class Link {
 public:
  virtual ~Link() = default;
  /// Sends side `from`'s message at cycle `now`. Real-time safe.
  virtual void Send(int from, const Message& m, std::uint64_t now) noexcept = 0;
  /// The newest message for side `to` that has arrived by cycle `now` and is newer than the
  /// last one delivered, into `out`; false if none. Real-time safe.
  virtual bool Receive(int to, std::uint64_t now, Message* out) noexcept = 0;
};

/// Both directions between side 0 and side 1, each an InProcessChannel with the configured
/// delay, jitter and loss; direction d (from side d) draws from seed 2 * config.seed + d.
class InProcessLink final : public Link {
 public:
  /// Throws ConfigError on a bad configuration.
  explicit InProcessLink(const LinkConfig& config);
  void Send(int from, const Message& m, std::uint64_t now) noexcept override;
  bool Receive(int to, std::uint64_t now, Message* out) noexcept override;
  /// Messages lost on the way from side `from`.
  std::uint64_t lost(int from) const noexcept { return channels_[from].lost(); }

 private:
  InProcessChannel channels_[2];
};

}  // namespace s4c
