#include <s4c/hw/relay.h>
#include <s4c/hw/address.h>

#include <s4c/hw/udp_link.h>

#include <arpa/inet.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <limits>
#include <string>
#include <tuple>

namespace s4c::hw {

namespace {

static_assert(sizeof(sockaddr_in) <= 16, "an arm's address is kept in 16 bytes");


bool SameAddress(const sockaddr_in& a, const sockaddr_in& b) noexcept {
  return a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
}

}  // namespace

void RelayConfig::Validate() const {
  to_follower.Validate("relay: to_follower");
  to_leader.Validate("relay: to_leader");
  // Parsed here as well as at Bind, so that a relay file's bad address is refused with its line.
  for (const auto& [field, key, optional] : {std::tuple{&leader_listen, "leader_listen", false},
                                             std::tuple{&follower_listen, "follower_listen", false},
                                             std::tuple{&leader, "leader", true},
                                             std::tuple{&follower, "follower", true}}) {
    if (optional && field->empty()) continue;  // an arm not given is learnt from its first datagram
    try {
      ParseIpv4Address(*field, key);
    } catch (const ConfigError& e) {
      const std::string prefix = std::string(key) + ": ", text = e.what();
      throw FieldError(field, key, text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : text);
    }
  }
}

Relay::Relay(const RelayConfig& config)
    : config_(config),
      to_follower_(config.to_follower, 0, "relay: to_follower"),
      to_leader_(config.to_leader, 1, "relay: to_leader") {
  Bind(&leader_, config.leader_listen, config.leader, "relay: leader");
  try {
    Bind(&follower_, config.follower_listen, config.follower, "relay: follower");
  } catch (...) {
    close(leader_.fd);
    throw;
  }
}

Relay::~Relay() {
  for (const Side* s : {&leader_, &follower_})
    if (s->fd >= 0) close(s->fd);
}

void Relay::Bind(Side* side, const std::string& listen, const std::string& arm, const char* what) {
  const std::string listen_what = std::string(what) + "_listen";
  const sockaddr_in local = ParseIpv4Address(listen, listen_what.c_str());
  if (!arm.empty()) {
    const sockaddr_in a = ParseIpv4Address(arm, what);
    std::memcpy(side->arm.data(), &a, sizeof a);
    side->has_arm = true;
  }
  side->fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (side->fd < 0) throw ConfigError(listen_what + ": socket: " + std::strerror(errno));
  if (bind(side->fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const std::string why = std::strerror(errno);
    close(side->fd);
    side->fd = -1;
    throw ConfigError(listen_what + ": cannot bind " + listen + ": " + why);
  }
  fcntl(side->fd, F_SETFL, fcntl(side->fd, F_GETFL, 0) | O_NONBLOCK);
  // A delayed direction holds up to Impairment::kCapacity datagrams and may release a burst of
  // them at once (after a reorder hold, say); room for that many in the kernel's buffers, as far
  // as net.core.{r,w}mem_max let it.
  const int bytes = Impairment::kCapacity * 2048;
  setsockopt(side->fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  setsockopt(side->fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  getsockname(side->fd, reinterpret_cast<sockaddr*>(&bound), &len);
  side->port = ntohs(bound.sin_port);
  char host[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &bound.sin_addr, host, sizeof host);
  side->listen = std::string(host) + ":" + std::to_string(side->port);
}

std::string Relay::PortsLine() const {
  return "s4c-relay: leader-side " + leader_.listen + " follower-side " + follower_.listen;
}

void Relay::Drain(Side* from, Impairment* into, double now) noexcept {
  for (;;) {
    sockaddr_in source{};
    socklen_t len = sizeof source;
    // MSG_TRUNC: the datagram's real length, so that one longer than the buffer is refused by
    // the impairment as oversize rather than forwarded cut short.
    const ssize_t n = recvfrom(from->fd, in_.data(), in_.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&source), &len);
    if (n < 0) return;  // EAGAIN: drained (or an error: nothing to take)
    if (!from->has_arm) {
      std::memcpy(from->arm.data(), &source, sizeof source);
      from->has_arm = true;
    } else {
      sockaddr_in arm;
      std::memcpy(&arm, from->arm.data(), sizeof arm);
      if (!SameAddress(arm, source)) {
        ++from->counters.strangers;
        continue;
      }
    }
    into->Offer(in_.data(), static_cast<std::size_t>(n), now);
  }
}

void Relay::Flush(Impairment* from, Side* to, double now) noexcept {
  while (from->Pop(now, &out_)) {
    if (!to->has_arm) {
      ++to->counters.unaddressed;
      continue;
    }
    const ssize_t n = sendto(to->fd, out_.bytes.data(), out_.size, 0, reinterpret_cast<const sockaddr*>(to->arm.data()),
                             sizeof(sockaddr_in));
    if (n != static_cast<ssize_t>(out_.size)) ++to->counters.send_errors;
  }
}

void Relay::Run(const std::atomic<bool>& stop, double duration) noexcept {
  // The default slack of 50 us would add that much to every timed wake-up.
  prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
  const double start = MonotonicSeconds();
  const double end = duration > 0.0 ? start + duration : std::numeric_limits<double>::infinity();
  pollfd fds[2] = {{leader_.fd, POLLIN, 0}, {follower_.fd, POLLIN, 0}};
  while (!stop.load(std::memory_order_relaxed)) {
    double now = MonotonicSeconds();
    Flush(&to_follower_, &follower_, now);
    Flush(&to_leader_, &leader_, now);
    if (now >= end) break;
    const double next = std::min({to_follower_.NextDue(), to_leader_.NextDue(), end, now + kMaxWait});
    const double wait = std::max(0.0, next - now);
    timespec ts;
    ts.tv_sec = static_cast<time_t>(wait);
    ts.tv_nsec = static_cast<long>((wait - static_cast<double>(ts.tv_sec)) * 1e9);
    fds[0].revents = fds[1].revents = 0;
    if (ppoll(fds, 2, &ts, nullptr) <= 0) continue;  // timeout, or a signal: flush and look again
    now = MonotonicSeconds();
    if (fds[0].revents) Drain(&leader_, &to_follower_, now);
    if (fds[1].revents) Drain(&follower_, &to_leader_, now);
  }
}

}  // namespace s4c::hw
