// UDP one-way latency on localhost: a leader and a follower link (hw/udp_link.h) ping-pong one
// packet at a time, directly and then through the relay with no impairment (hw/relay.h), and
// the half round trips are summarized: median, 99th percentile and maximum [us]. The difference
// between the two is what the relay itself adds.
//
// One thread plays both arms and busy-polls the receiving one (yielding the core between polls),
// so a half round trip is a send, the kernel's loopback and a receive, with no scheduler wake-up
// at the arms' ends (an arm process that reads its link once per 2 ms cycle adds up to a cycle
// on top of these figures). Through the relay, its thread wakes from ppoll() for every packet:
// that wake-up is part of what it adds.
//
// usage: bench_udp_link [exchanges]   (default 20000, after 500 to warm up)

#include <s4c/hw/relay.h>
#include <s4c/hw/udp_link.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

using namespace s4c;
using namespace s4c::hw;

namespace {

struct Summary {
  double median, p99, max;
  int timeouts;
};

std::string Local(int port) { return "127.0.0.1:" + std::to_string(port); }

bool Await(UdpLink& link, int side, Message* m) {
  const double until = MonotonicSeconds() + 1.0;
  while (!link.Receive(side, 0, m)) {
    if (MonotonicSeconds() > until) return false;
    std::this_thread::yield();  // on a loaded machine the relay's thread may need this core
  }
  return true;
}

Summary PingPong(UdpLink& leader, UdpLink& follower, int exchanges) {
  Message out;
  out.q.setZero(4);
  out.dq = out.ddq = out.tau_ext = out.q;
  Message in = out;
  std::vector<double> half;
  half.reserve(static_cast<std::size_t>(exchanges));
  int timeouts = 0;
  constexpr int kWarmUp = 500;
  for (int k = 0; k < kWarmUp + exchanges; ++k) {
    out.t = 0.002 * k;
    const double t0 = MonotonicSeconds();
    leader.Send(0, out, 0);
    if (!Await(follower, 1, &in)) {
      ++timeouts;
      continue;
    }
    follower.Send(1, out, 0);
    if (!Await(leader, 0, &in)) {
      ++timeouts;
      continue;
    }
    const double t1 = MonotonicSeconds();
    if (k >= kWarmUp) half.push_back(0.5 * (t1 - t0) * 1e6);
  }
  std::sort(half.begin(), half.end());
  const auto at = [&](double p) { return half[std::min(half.size() - 1, static_cast<std::size_t>(p * half.size()))]; };
  return {at(0.5), at(0.99), half.back(), timeouts};
}

void Print(const char* what, const Summary& s, int n) {
  std::printf("%-34s RTT/2 median %7.1f us   p99 %7.1f us   max %8.1f us   (%d exchanges, %d timed out)\n", what,
              s.median, s.p99, s.max, n, s.timeouts);
}

}  // namespace

int main(int argc, char** argv) {
  const int exchanges = argc > 1 ? std::atoi(argv[1]) : 20000;
  if (exchanges < 1) {
    std::fprintf(stderr, "usage: bench_udp_link [exchanges >= 1]\n");
    return 2;
  }
  UdpLink leader({PacketRole::kLeader, 4, "127.0.0.1:0", ""});
  UdpLink follower({PacketRole::kFollower, 4, "127.0.0.1:0", ""});

  leader.SetPeer(Local(follower.local_port()));
  follower.SetPeer(Local(leader.local_port()));
  const Summary direct = PingPong(leader, follower, exchanges);
  Print("direct (loopback)", direct, exchanges);

  RelayConfig c;  // no impairment
  c.leader = Local(leader.local_port());
  c.follower = Local(follower.local_port());
  Relay relay(c);
  std::atomic<bool> stop{false};
  std::thread loop([&] { relay.Run(stop, 0.0); });
  leader.SetPeer(Local(relay.leader_port()));
  follower.SetPeer(Local(relay.follower_port()));
  // The links' sequence numbers keep counting, so nothing from the direct run is taken as new.
  const Summary relayed = PingPong(leader, follower, exchanges);
  stop = true;
  loop.join();
  Print("through s4c-relay (no impairment)", relayed, exchanges);
  std::printf("%-34s median %7.1f us   p99 %7.1f us\n", "the relay adds, one way", relayed.median - direct.median,
              relayed.p99 - direct.p99);
  return direct.timeouts + relayed.timeouts == 0 ? 0 : 1;
}
