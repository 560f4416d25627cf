#include <s4c/controller/teleop/link.h>

#include <string>

namespace s4c {

void LinkConfig::Validate() const {
  if (delay_cycles < 0)
    throw FieldError(&delay_cycles, "link: delay_cycles", "expected >= 0, found " + std::to_string(delay_cycles));
  if (jitter_cycles < 0)
    throw FieldError(&jitter_cycles, "link: jitter_cycles", "expected >= 0, found " + std::to_string(jitter_cycles));
  if (delay_cycles + jitter_cycles >= InProcessChannel::kCapacity)
    throw FieldError(&delay_cycles, "link: delay_cycles",
                     "delay + jitter of " + std::to_string(delay_cycles + jitter_cycles) +
                         " cycles exceeds the queue of " + std::to_string(InProcessChannel::kCapacity));
  if (!(loss >= 0.0) || !(loss < 1.0))
    throw FieldError(&loss, "link: loss", "expected 0 <= loss < 1, found " + FormatNumber(loss));
}

InProcessChannel::InProcessChannel(const LinkConfig& config) : config_(config), rng_(config.seed) {
  config.Validate();
}

void InProcessChannel::Send(const Message& m, std::uint64_t now) noexcept {
  if (config_.loss > 0 && uniform_(rng_) < config_.loss) {
    ++lost_;
    return;
  }
  std::uint64_t delay = static_cast<std::uint64_t>(config_.delay_cycles);
  if (config_.jitter_cycles > 0)
    delay += static_cast<std::uint64_t>(uniform_(rng_) * (config_.jitter_cycles + 1)) %
             static_cast<std::uint64_t>(config_.jitter_cycles + 1);
  Slot& slot = slots_[m.sequence % kCapacity];
  slot.arrival = now + delay;
  slot.used = true;
  slot.message = m;
}

bool InProcessChannel::Receive(std::uint64_t now, Message* out) noexcept {
  // The newest arrived message (by sequence) that is newer than what was delivered before;
  // jitter can reorder arrivals, and an older message arriving late is ignored.
  const Slot* best = nullptr;
  for (const Slot& s : slots_)
    if (s.used && s.arrival <= now && (!delivered_any_ || s.message.sequence > last_delivered_) &&
        (!best || s.message.sequence > best->message.sequence))
      best = &s;
  if (!best) return false;
  *out = best->message;
  last_delivered_ = best->message.sequence;
  delivered_any_ = true;
  return true;
}

}  // namespace s4c
