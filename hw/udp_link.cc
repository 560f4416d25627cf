#include <s4c/hw/udp_link.h>
#include <s4c/hw/address.h>

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace s4c::hw {

static_assert(sizeof(sockaddr_in) <= 16, "the peer address is kept in 16 bytes");

sockaddr_in ParseIpv4Address(const std::string& text, const char* what) {
  const auto colon = text.rfind(':');
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (colon == std::string::npos)
    throw ConfigError(std::string(what) + ": expected address:port, found '" + text + "'");
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  char* end = nullptr;
  errno = 0;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || errno != 0 || p < 0 || p > 65535)
    throw ConfigError(std::string(what) + ": expected a port 0..65535 after ':', found '" + port + "' in '" + text + "'");
  if (inet_pton(AF_INET, (host == "localhost" ? std::string("127.0.0.1") : host).c_str(), &a.sin_addr) != 1)
    throw ConfigError(std::string(what) + ": expected an IPv4 address before ':', found '" + host + "' in '" + text + "'");
  a.sin_port = htons(static_cast<std::uint16_t>(p));
  return a;
}

double MonotonicSeconds() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

UdpLink::UdpLink(const UdpLinkConfig& c)
    : role_(c.role), joints_(c.joints), restart_silence_(c.restart_silence),
      decoder_(c.role == PacketRole::kLeader ? PacketRole::kFollower : PacketRole::kLeader, c.joints) {
  if (c.joints < 1 || c.joints > kPacketJoints)
    throw ConfigError("udp link: joints: expected 1.." + std::to_string(kPacketJoints) + ", found " + std::to_string(c.joints));
  const sockaddr_in local = ParseIpv4Address(c.local, "udp link: local");
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw ConfigError(std::string("udp link: socket: ") + std::strerror(errno));
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const std::string why = std::strerror(errno);
    close(fd_);
    throw ConfigError("udp link: local: cannot bind " + c.local + ": " + why);
  }
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_port_ = ntohs(bound.sin_port);
  if (!c.peer.empty()) SetPeer(c.peer);
  for (JointVector* v : {&newest_.q, &newest_.dq, &newest_.ddq, &newest_.tau_ext, &newest_.energy_in})
    v->setZero(joints_);
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) close(fd_);
}

void UdpLink::SetPeer(const std::string& peer) {
  const sockaddr_in a = ParseIpv4Address(peer, "udp link: peer");
  std::memcpy(peer_.data(), &a, sizeof a);
  has_peer_ = true;
}

void UdpLink::SendWithStatus(const Message& m, Status status) noexcept {
  if (!has_peer_) return;
  PacketHeader h;
  h.role = role_;
  h.status = status;
  const double now = MonotonicSeconds();
  h.echo_sequence = echo_sequence_;
  h.echo_time = echo_time_;
  h.echo_hold = echo_sequence_ ? now - echo_received_at_ : 0.0;
  Message numbered = m;  // the link numbers its own packets, whatever the side's count
  numbered.sequence = ++sequence_;
  if (EncodePacket(numbered, h, &out_) != Status::kOk) {
    ++send_errors_;
    return;
  }
  sent_sequence_[sequence_ % kHistory] = sequence_;
  sent_at_[sequence_ % kHistory] = now;
  const ssize_t n = sendto(fd_, out_.data(), out_.size(), 0, reinterpret_cast<const sockaddr*>(peer_.data()),
                           sizeof(sockaddr_in));
  if (n == static_cast<ssize_t>(out_.size()))
    ++sent_;
  else
    ++send_errors_;
}

void UdpLink::Send(int from, const Message& m, std::uint64_t) noexcept {
  if (from == side()) SendWithStatus(m, m.status);
}

bool UdpLink::Receive(int to, std::uint64_t, Message* out) noexcept {
  if (to != side()) return false;
  for (;;) {
    const ssize_t n = recv(fd_, in_.data(), in_.size(), 0);
    if (n < 0) break;  // EAGAIN: drained (or an error: nothing to take)
    Message m = newest_;
    PacketHeader h;
    const double arrived = MonotonicSeconds();
    decoder_.set_restart_allowed(accepted_any_ && arrived - accepted_at_ > restart_silence_);
    if (decoder_.Decode(in_.data(), static_cast<std::size_t>(n), &m, &h) != PacketVerdict::kAccepted) continue;
    const double now = arrived;
    accepted_any_ = true;
    accepted_at_ = now;
    newest_ = m;
    fresh_ = true;
    peer_status_ = h.status;
    echo_sequence_ = m.sequence;
    echo_time_ = m.t;
    echo_received_at_ = now;
    if (h.echo_sequence && sent_sequence_[h.echo_sequence % kHistory] == h.echo_sequence)
      round_trip_ = now - sent_at_[h.echo_sequence % kHistory] - h.echo_hold;
  }
  if (!fresh_) return false;
  *out = newest_;
  fresh_ = false;
  return true;
}

}  // namespace s4c::hw
