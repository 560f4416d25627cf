// The relay (hw/relay.h) between two UDP link ends on localhost, its loop in a thread of the
// test: corrupted packets are all refused by the decoder and no accepted one differs from what
// was sent; lost ones are missing; the delay shows in both sides' round trip; duplicated and
// reordered ones are refused as old sequences; arm addresses are learnt and strangers dropped;
// the loop stops on request and after its duration, and allocates nothing while it runs.

#include <s4c/hw/relay.h>
#include <s4c/hw/udp_link.h>
#include "tests/support/alloc_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;

std::string Local(int port) { return "127.0.0.1:" + std::to_string(port); }

// Message k: every value its own, so that a damaged field would show.
Message MakeMessage(std::uint64_t k) {
  Message m;
  m.t = 0.002 * static_cast<double>(k);
  m.q.resize(4);
  m.dq.resize(4);
  m.ddq.resize(4);
  m.tau_ext.resize(4);
  for (int j = 0; j < 4; ++j) {
    const double x = static_cast<double>(k) + 0.125 * j;
    m.q(j) = std::sin(x);
    m.dq(j) = std::cos(x);
    m.ddq(j) = -x;
    m.tau_ext(j) = 1e-3 * x;
  }
  return m;
}

std::uint64_t Processed(const PacketDecoder& d) {
  std::uint64_t n = 0;
  for (int v = 0; v < static_cast<int>(PacketVerdict::kCount); ++v) n += d.count(static_cast<PacketVerdict>(v));
  return n;
}

void ExpectBinomial(std::uint64_t count, std::uint64_t n, double p, const char* what) {
  const double mean = static_cast<double>(n) * p, sigma = std::sqrt(static_cast<double>(n) * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(count), mean, 5.0 * sigma) << what << " over " << n;
}

// A leader and a follower link, each with the relay's socket facing it as its peer, and the
// relay's loop in a thread.
struct Rig {
  UdpLink leader{{PacketRole::kLeader, 4, "127.0.0.1:0", ""}};
  UdpLink follower{{PacketRole::kFollower, 4, "127.0.0.1:0", ""}};
  std::unique_ptr<Relay> relay;
  std::atomic<bool> stop{false};
  std::thread loop;
  long loop_allocations = -1;  // what the relay's loop allocated (-1: not counted)

  explicit Rig(const ImpairmentConfig& both, bool tell_addresses = true) {
    RelayConfig c;
    c.to_follower = c.to_leader = both;
    if (tell_addresses) {
      c.leader = Local(leader.local_port());
      c.follower = Local(follower.local_port());
    }
    relay = std::make_unique<Relay>(c);
    leader.SetPeer(Local(relay->leader_port()));
    follower.SetPeer(Local(relay->follower_port()));
    loop = std::thread([this] {
      testing::NoAllocScope guard;  // counts this thread's allocations only
      relay->Run(stop, 0.0);
      if (testing::kAllocationCounting) loop_allocations = guard.allocations();
    });
  }
  ~Rig() { Stop(); }
  // Stops the loop; the relay's counters may be read after.
  void Stop() {
    stop = true;
    if (loop.joinable()) loop.join();
  }
  // Sends messages 1..n from the leader, `gap` apart, draining the follower as it goes; then
  // drains it for `settle` seconds more and stops the relay, so its counters are final.
  void Stream(std::uint64_t n, std::chrono::microseconds gap, double settle) {
    Message m;
    for (std::uint64_t k = 1; k <= n; ++k) {
      leader.Send(0, MakeMessage(k), 0);
      follower.Receive(1, 0, &m);
      std::this_thread::sleep_for(gap);
    }
    Settle(settle);
    Stop();
  }
  // Drains the follower for `seconds`.
  void Settle(double seconds) {
    Message m;
    const double until = MonotonicSeconds() + seconds;
    while (MonotonicSeconds() < until) {
      follower.Receive(1, 0, &m);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
};

TEST(Relay, EveryCorruptedPacketIsRefusedAndNoAcceptedOneDiffers) {
  ImpairmentConfig c;
  c.corrupt = 0.2;
  c.seed = 3;
  Rig rig(c);
  constexpr std::uint64_t kN = 2000;
  std::uint64_t accepted = 0;
  for (std::uint64_t k = 1; k <= kN; ++k) {
    const Message sent = MakeMessage(k);
    rig.leader.Send(0, sent, 0);
    // One packet at a time, so that each accepted one is delivered, not just the newest.
    const double until = MonotonicSeconds() + 1.0;
    Message m;
    bool got = false;
    while (Processed(rig.follower.decoder()) < k && MonotonicSeconds() < until) got |= rig.follower.Receive(1, 0, &m);
    got |= rig.follower.Receive(1, 0, &m);
    ASSERT_EQ(Processed(rig.follower.decoder()), k) << "packet " << k << " did not arrive";
    if (!got) continue;
    ++accepted;
    ASSERT_EQ(m.sequence, k);
    ASSERT_EQ(m.t, sent.t) << k;
    ASSERT_EQ(m.q, sent.q) << k;
    ASSERT_EQ(m.dq, sent.dq) << k;
    ASSERT_EQ(m.ddq, sent.ddq) << k;
    ASSERT_EQ(m.tau_ext, sent.tau_ext) << k;
  }
  rig.Stop();
  const ImpairmentCounters& n = rig.relay->to_follower().counters();
  const PacketDecoder& d = rig.follower.decoder();
  EXPECT_EQ(n.received, kN);
  EXPECT_EQ(n.forwarded, kN);
  ExpectBinomial(n.corrupted, kN, c.corrupt, "corrupted");
  EXPECT_EQ(accepted, kN - n.corrupted);
  EXPECT_EQ(d.count(PacketVerdict::kAccepted), accepted);
  // Damage is caught by the checksum, or before it when it hit the magic or the version.
  EXPECT_EQ(d.count(PacketVerdict::kBadChecksum) + d.count(PacketVerdict::kWrongMagic) +
                d.count(PacketVerdict::kWrongVersion),
            n.corrupted);
  EXPECT_EQ(d.refused(), n.corrupted);
  EXPECT_GT(d.count(PacketVerdict::kBadChecksum), 0u);
  if (testing::kAllocationCounting) {
    EXPECT_EQ(rig.loop_allocations, 0);
  }
}

TEST(Relay, LostPacketsAreMissing) {
  ImpairmentConfig c;
  c.loss = 0.2;
  c.seed = 4;
  Rig rig(c);
  constexpr std::uint64_t kN = 2000;
  rig.Stream(kN, std::chrono::microseconds(100), 0.05);
  const ImpairmentCounters& n = rig.relay->to_follower().counters();
  const std::uint64_t arrived = rig.follower.decoder().count(PacketVerdict::kAccepted);
  EXPECT_EQ(n.received, kN);
  EXPECT_EQ(arrived, kN - n.lost);
  EXPECT_EQ(rig.follower.decoder().refused(), 0u);
  ExpectBinomial(kN - arrived, kN, c.loss, "missing");
}

TEST(Relay, TheDelayShowsInBothSidesRoundTrip) {
  ImpairmentConfig c;
  c.delay = 0.050;
  Rig rig(c);
  Message m;
  // Both sides at 1 kHz for 0.4 s: each round trip is two delays plus at most a cycle of
  // waiting at each end before a packet is read.
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= 400; ++k) {
    rig.leader.Send(0, MakeMessage(static_cast<std::uint64_t>(k)), 0);
    rig.follower.Send(1, MakeMessage(static_cast<std::uint64_t>(k)), 0);
    rig.leader.Receive(0, 0, &m);
    rig.follower.Receive(1, 0, &m);
    std::this_thread::sleep_until(start + std::chrono::milliseconds(k));
  }
  rig.Stop();
  for (const UdpLink* side : {&rig.leader, &rig.follower}) {
    EXPECT_GE(side->round_trip(), 2 * c.delay);
    EXPECT_LT(side->round_trip(), 2 * c.delay + 0.006);
  }
  std::printf("round trip through a 50 ms relay: leader %.2f ms, follower %.2f ms\n", 1e3 * rig.leader.round_trip(),
              1e3 * rig.follower.round_trip());
}

TEST(Relay, DuplicatesAreRefusedAsRepeatedSequences) {
  ImpairmentConfig c;
  c.duplicate = 0.3;
  c.seed = 5;
  Rig rig(c);
  constexpr std::uint64_t kN = 1000;
  rig.Stream(kN, std::chrono::microseconds(200), 0.05);
  const ImpairmentCounters& n = rig.relay->to_follower().counters();
  const PacketDecoder& d = rig.follower.decoder();
  ExpectBinomial(n.duplicated, kN, c.duplicate, "duplicated");
  EXPECT_EQ(n.forwarded, kN + n.duplicated);
  EXPECT_EQ(d.count(PacketVerdict::kAccepted), kN);
  EXPECT_EQ(d.count(PacketVerdict::kOldSequence), n.duplicated);
  EXPECT_EQ(d.refused(), n.duplicated);
}

TEST(Relay, ReorderedPacketsAreRefusedAsOldSequences) {
  ImpairmentConfig c;
  c.reorder = 0.2;
  c.reorder_delay = 0.020;  // forty sends: a busy machine's late wake-up does not undo it
  c.seed = 6;
  Rig rig(c);
  constexpr std::uint64_t kN = 1000;
  rig.Stream(kN, std::chrono::microseconds(500), 0.1);
  const ImpairmentCounters& n = rig.relay->to_follower().counters();
  const PacketDecoder& d = rig.follower.decoder();
  ExpectBinomial(n.reordered, kN, c.reorder, "reordered");
  const std::uint64_t old = d.count(PacketVerdict::kOldSequence);
  EXPECT_EQ(d.count(PacketVerdict::kAccepted) + old, kN);
  // Each held-back packet that a later one overtook is refused; nearly all were overtaken.
  EXPECT_LE(old, n.reordered);
  EXPECT_GE(old, n.reordered * 9 / 10);
  EXPECT_EQ(d.refused(), old);
}

// Sends one datagram from a socket of its own (neither arm) to `port`.
void SendStranger(int port) {
  const int raw = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  const char junk[] = "not an arm";
  sendto(raw, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  close(raw);
}

bool ReceiveWithin(UdpLink& link, int side, Message* out, double seconds = 1.0) {
  const double until = MonotonicSeconds() + seconds;
  while (MonotonicSeconds() < until) {
    if (link.Receive(side, 0, out)) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return false;
}

TEST(Relay, ArmAddressesAreLearntFromTheirFirstPacketAndStrangersDropped) {
  Rig rig(ImpairmentConfig{}, /*tell_addresses=*/false);
  Message m;
  // The follower speaks first: the relay learns it, but has nowhere to send its packet yet.
  rig.follower.Send(1, MakeMessage(1), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  rig.leader.Send(0, MakeMessage(2), 0);
  ASSERT_TRUE(ReceiveWithin(rig.follower, 1, &m));
  EXPECT_EQ(m.t, MakeMessage(2).t);
  rig.follower.Send(1, MakeMessage(3), 0);
  ASSERT_TRUE(ReceiveWithin(rig.leader, 0, &m));
  EXPECT_EQ(m.t, MakeMessage(3).t);
  SendStranger(rig.relay->leader_port());
  SendStranger(rig.relay->follower_port());
  SendStranger(rig.relay->follower_port());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  rig.Stop();
  EXPECT_EQ(rig.relay->leader_side().unaddressed, 1u);
  EXPECT_EQ(rig.relay->follower_side().unaddressed, 0u);
  EXPECT_EQ(rig.relay->leader_side().strangers, 1u);
  EXPECT_EQ(rig.relay->follower_side().strangers, 2u);
  EXPECT_EQ(rig.relay->to_leader().counters().received, 2u);
  EXPECT_EQ(rig.relay->to_follower().counters().forwarded, 1u);
  EXPECT_EQ(rig.leader.decoder().refused() + rig.follower.decoder().refused(), 0u);
  if (testing::kAllocationCounting) {
    EXPECT_EQ(rig.loop_allocations, 0);
  }
}

TEST(Relay, TheLoopEndsAfterItsDurationOrOnRequest) {
  Relay relay(RelayConfig{});
  std::atomic<bool> stop{false};
  double t0 = MonotonicSeconds();
  relay.Run(stop, 0.05);
  const double ran = MonotonicSeconds() - t0;
  EXPECT_GE(ran, 0.05);
  EXPECT_LT(ran, 0.5);
  std::thread loop([&] { relay.Run(stop, 0.0); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  t0 = MonotonicSeconds();
  stop = true;
  loop.join();
  EXPECT_LT(MonotonicSeconds() - t0, 0.5);  // within kMaxWait, bounded loosely for busy CI
  EXPECT_THAT(relay.PortsLine(), ::testing::MatchesRegex("s4c-relay: leader-side 127\\.0\\.0\\.1:[0-9]+ "
                                                         "follower-side 127\\.0\\.0\\.1:[0-9]+"));
  EXPECT_EQ(relay.leader_listen(), Local(relay.leader_port()));
}

TEST(Relay, BadAddressesAndSettingsAreRefusedByName) {
  const auto message = [](auto change) {
    RelayConfig c;
    change(&c);
    try {
      Relay relay(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message([](RelayConfig* c) { c->leader_listen = "127.0.0.1"; }),
              HasSubstr("relay: leader_listen: expected address:port, found '127.0.0.1'"));
  EXPECT_THAT(message([](RelayConfig* c) { c->follower = "wam-pc:5555"; }),
              HasSubstr("relay: follower: expected an IPv4 address before ':', found 'wam-pc'"));
  EXPECT_THAT(message([](RelayConfig* c) { c->to_leader.loss = 1.0; }), HasSubstr("relay: to_leader: loss: expected"));
  Relay taken{RelayConfig{}};
  EXPECT_THAT(message([&](RelayConfig* c) { c->follower_listen = Local(taken.follower_port()); }),
              HasSubstr("relay: follower_listen: cannot bind"));
}

}  // namespace
}  // namespace s4c::hw
