#include <s4c/controller/run/link.h>

namespace s4c {
namespace {

LinkConfig Direction(LinkConfig config, int from) {
  config.seed = config.seed * 2 + static_cast<std::uint64_t>(from);
  return config;
}

}  // namespace

InProcessLink::InProcessLink(const LinkConfig& config)
    : channels_{InProcessChannel(Direction(config, 0)), InProcessChannel(Direction(config, 1))} {}

void InProcessLink::Send(int from, const Message& m, std::uint64_t now) noexcept {
  if (from == 0 || from == 1) channels_[from].Send(m, now);
}

bool InProcessLink::Receive(int to, std::uint64_t now, Message* out) noexcept {
  return (to == 0 || to == 1) && channels_[1 - to].Receive(now, out);
}

}  // namespace s4c
