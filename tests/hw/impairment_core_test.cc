// The relay's impairment model (hw/impairment.h) on its own: each rate within a binomial
// 5-sigma bound over 100k datagrams, delays within their bounds, reordering that reorders only
// what it held back, duplicates that are exact copies, damage of exactly the drawn bits, the same
// decisions from the same seed and different ones otherwise, overflow counted, bad settings
// refused by name, and no allocation.

#include <s4c/hw/impairment.h>
#include <s4c/hw/packet.h>
#include "tests/support/alloc_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;

constexpr double kPeriod = 0.002;  // the link's 500 Hz
constexpr std::size_t kSize = kPacketSize;  // the link's datagrams

// Datagram k: bytes that differ from every other datagram's.
std::array<std::uint8_t, kSize> Payload(std::uint64_t k) {
  std::array<std::uint8_t, kSize> b{};
  for (std::size_t i = 0; i < kSize; ++i) b[i] = static_cast<std::uint8_t>((k * 131 + i * 7 + (k >> 8)) & 0xFF);
  return b;
}

int DifferingBits(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  int bits = 0;
  for (std::size_t i = 0; i < n; ++i) bits += static_cast<int>(std::bitset<8>(a[i] ^ b[i]).count());
  return bits;
}

// |count - n p| within 5 standard deviations of a binomial(n, p).
void ExpectBinomial(std::uint64_t count, std::uint64_t n, double p, const char* what) {
  const double mean = static_cast<double>(n) * p, sigma = std::sqrt(static_cast<double>(n) * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(count), mean, 5.0 * sigma) << what << " over " << n;
}

TEST(Impairment, EveryRateDelayAndCopyIsWhatItSays) {
  ImpairmentConfig c;
  c.delay = 0.010;
  c.jitter = 0.004;
  c.loss = 0.1;
  c.duplicate = 0.05;
  c.reorder = 0.08;
  c.reorder_delay = 0.007;
  c.corrupt = 0.2;
  c.corrupt_bits = 4;
  c.seed = 7;
  Impairment imp(c, 0);
  constexpr std::uint64_t kN = 100000;
  std::vector<ImpairmentDecision> decided(kN);
  struct Out {
    double offered, due;
    std::size_t size;
    std::array<std::uint8_t, kSize> bytes;
  };
  std::vector<Out> out;
  Datagram d;
  for (std::uint64_t k = 0; k < kN + 20; ++k) {
    const double now = static_cast<double>(k) * kPeriod;
    if (k < kN) {
      const auto bytes = Payload(k);
      decided[k] = imp.Offer(bytes.data(), bytes.size(), now);
    }
    while (imp.Pop(now, &d)) {
      out.push_back({d.offered, d.due, d.size, {}});
      std::memcpy(out.back().bytes.data(), d.bytes.data(), std::min(d.size, kSize));
    }
  }
  ASSERT_EQ(imp.queued(), 0);

  const ImpairmentCounters& n = imp.counters();
  EXPECT_EQ(n.received, kN);
  EXPECT_EQ(n.overflow, 0u);
  ExpectBinomial(n.lost, kN, c.loss, "lost");
  const std::uint64_t kept = kN - n.lost;
  ExpectBinomial(n.corrupted, kept, c.corrupt, "corrupted");
  ExpectBinomial(n.reordered, kept, c.reorder, "reordered");
  ExpectBinomial(n.duplicated, kept, c.duplicate, "duplicated");
  EXPECT_EQ(n.forwarded, kept + n.duplicated);
  EXPECT_EQ(n.received, n.lost + n.forwarded + n.overflow + imp.queued() - n.duplicated);
  ASSERT_EQ(out.size(), n.forwarded);

  // Each copy: its delay within bounds, its damage exactly the bits drawn, a duplicate right
  // behind its original and identical to it, and only a held-back datagram ever overtaken.
  std::map<std::uint64_t, int> copies;
  std::uint64_t newest = 0, inversions = 0, flipped_total = 0, flipped_max = 0;
  bool any = false;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Out& g = out[i];
    const auto k = static_cast<std::uint64_t>(std::llround(g.offered / kPeriod));
    ASSERT_LT(k, kN);
    const ImpairmentDecision& dk = decided[k];
    ASSERT_FALSE(dk.lost) << "datagram " << k << " was lost and came out";
    EXPECT_EQ(g.due, dk.due);
    const double delay = g.due - g.offered, hold = dk.reordered ? c.reorder_delay : 0.0;
    EXPECT_GE(delay, c.delay + hold - 1e-12) << k;
    EXPECT_LT(delay, c.delay + c.jitter + hold + 1e-12) << k;
    ASSERT_EQ(g.size, kSize);
    const auto original = Payload(k);
    const int bits = DifferingBits(g.bytes.data(), original.data(), kSize);
    EXPECT_EQ(bits, dk.flipped_bits) << k;
    EXPECT_LE(bits, c.corrupt_bits);
    const bool first = ++copies[k] == 1;
    if (dk.flipped_bits && first) {
      flipped_total += static_cast<std::uint64_t>(bits);
      flipped_max = std::max<std::uint64_t>(flipped_max, static_cast<std::uint64_t>(bits));
    }
    if (!first) {
      ASSERT_TRUE(dk.duplicated) << k;
      ASSERT_GT(i, 0u);
      EXPECT_EQ(out[i - 1].offered, g.offered);
      EXPECT_EQ(std::memcmp(out[i - 1].bytes.data(), g.bytes.data(), kSize), 0) << "duplicate " << k << " differs";
      continue;
    }
    if (any && k < newest) {
      ++inversions;
      EXPECT_TRUE(dk.reordered) << "datagram " << k << " overtaken without being held back";
    }
    if (!any || k > newest) newest = k;
    any = true;
  }
  for (const auto& [k, count] : copies) EXPECT_EQ(count, decided[k].duplicated ? 2 : 1) << k;
  // A 7 ms hold at 2 ms spacing: nearly every held datagram is overtaken.
  EXPECT_GT(inversions, n.reordered * 9 / 10);
  EXPECT_LE(inversions, n.reordered);
  // 1..4 bits, uniform: a mean of 2.5.
  EXPECT_EQ(flipped_max, 4u);
  EXPECT_NEAR(static_cast<double>(flipped_total) / static_cast<double>(n.corrupted), 2.5, 0.05);
}

TEST(Impairment, JitterAloneKeepsTheOrder) {
  ImpairmentConfig c;
  c.delay = 0.001;
  c.jitter = 0.010;  // five periods: overtaking would be common if jitter reordered
  Impairment imp(c, 0);
  Datagram d;
  double last_offered = -1.0, lo = 1.0, hi = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double now = k * kPeriod;
    const std::uint8_t byte = 1;
    imp.Offer(&byte, 1, now);
    while (imp.Pop(now, &d)) {
      EXPECT_GT(d.offered, last_offered);
      last_offered = d.offered;
      lo = std::min(lo, d.due - d.offered);
      hi = std::max(hi, d.due - d.offered);
    }
  }
  EXPECT_GE(lo, c.delay);
  EXPECT_LT(hi, c.delay + c.jitter);
  EXPECT_GT(hi - lo, 0.9 * c.jitter);  // the whole range is used
}

std::vector<ImpairmentDecision> Decisions(const ImpairmentConfig& c, std::uint64_t stream) {
  Impairment imp(c, stream);
  std::vector<ImpairmentDecision> v;
  Datagram d;
  for (int k = 0; k < 2000; ++k) {
    const auto bytes = Payload(static_cast<std::uint64_t>(k));
    v.push_back(imp.Offer(bytes.data(), bytes.size(), k * kPeriod));
    while (imp.Pop(k * kPeriod, &d)) {
    }
  }
  return v;
}

TEST(Impairment, TheSameSeedDecidesTheSameAndAnotherSeedOrStreamDoesNot) {
  ImpairmentConfig c;
  c.jitter = 0.003;
  c.loss = c.duplicate = c.reorder = c.corrupt = 0.1;
  c.seed = 42;
  const auto a = Decisions(c, 0);
  EXPECT_EQ(a, Decisions(c, 0));
  EXPECT_NE(a, Decisions(c, 1));
  ImpairmentConfig other = c;
  other.seed = 43;
  EXPECT_NE(a, Decisions(other, 0));
  int lost = 0;
  for (const auto& d : a) lost += d.lost;
  EXPECT_GT(lost, 0);  // the comparison is over decisions that vary
}

TEST(Impairment, AFullQueueDropsAndCountsTheOverflow) {
  ImpairmentConfig c;
  c.delay = 1.0;
  Impairment imp(c, 0);
  const std::uint8_t byte = 0;
  for (int k = 0; k < Impairment::kCapacity + 10; ++k) imp.Offer(&byte, 1, 0.0);
  EXPECT_EQ(imp.queued(), Impairment::kCapacity);
  EXPECT_EQ(imp.counters().overflow, 10u);
  EXPECT_EQ(imp.counters().received, imp.counters().overflow + static_cast<std::uint64_t>(imp.queued()));
  EXPECT_EQ(imp.NextDue(), 1.0);
  Datagram d;
  EXPECT_FALSE(imp.Pop(0.999, &d));
  int popped = 0;
  while (imp.Pop(1.0, &d)) ++popped;
  EXPECT_EQ(popped, Impairment::kCapacity);
  EXPECT_TRUE(std::isinf(imp.NextDue()));
  // Too long for the queue's slots: dropped before it is received.
  std::vector<std::uint8_t> big(kMaxDatagram + 1, 0);
  EXPECT_TRUE(imp.Offer(big.data(), big.size(), 2.0).lost);
  EXPECT_EQ(imp.counters().oversize, 1u);
  EXPECT_EQ(imp.counters().received, static_cast<std::uint64_t>(Impairment::kCapacity + 10));
}

TEST(Impairment, BadSettingsAreRefusedByName) {
  const auto message = [](auto change) {
    ImpairmentConfig c;
    change(&c);
    try {
      c.Validate("relay: to_leader");
    } catch (const FieldError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message([](ImpairmentConfig*) {}), "accepted");
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->delay = -0.001; }),
              HasSubstr("relay: to_leader: delay: expected a time >= 0 [s], found -0.001"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->jitter = NAN; }), HasSubstr("jitter: expected a time >= 0"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->delay = 9.0, c->jitter = 2.0; }), HasSubstr("exceeds 10 s"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->loss = 1.0; }), HasSubstr("loss: expected 0 <= loss < 1, found 1"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->duplicate = 1.5; }),
              HasSubstr("duplicate: expected a probability in 0..1, found 1.5"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->reorder = -0.1; }), HasSubstr("reorder: expected a probability"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->corrupt = 2; }), HasSubstr("corrupt: expected a probability"));
  EXPECT_THAT(message([](ImpairmentConfig* c) { c->corrupt_bits = 0; }), HasSubstr("corrupt_bits: expected 1..64, found 0"));
  ImpairmentConfig c;
  c.loss = -1;
  EXPECT_THROW(Impairment(c, 0), FieldError);
}

TEST(Impairment, OfferAndPopAllocateNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  ImpairmentConfig c;
  c.delay = 0.004;
  c.jitter = 0.002;
  c.loss = c.duplicate = c.reorder = c.corrupt = 0.2;
  Impairment imp(c, 0);
  const auto bytes = Payload(3);
  Datagram d;
  testing::NoAllocScope guard;
  for (int k = 0; k < 3000; ++k) {
    imp.Offer(bytes.data(), bytes.size(), k * kPeriod);
    while (imp.Pop(k * kPeriod, &d)) {
    }
  }
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_GT(imp.counters().forwarded, 0u);
}

}  // namespace
}  // namespace s4c::hw
