// The UDP link's packet (hw/packet.h): its layout on the wire, each refusal of the decoder with
// its counter, the newest-wins rule, and a fuzz run of random and mutated datagrams in which no
// invalid one may be accepted.

#include <s4c/hw/packet.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace s4c::hw {
namespace {

Message MakeMessage(std::uint64_t sequence, int n = 4) {
  Message m;
  m.sequence = sequence;
  m.t = 0.002 * static_cast<double>(sequence);
  for (JointVector* v : {&m.q, &m.dq, &m.ddq, &m.tau_ext, &m.energy_in}) v->resize(n);
  for (int j = 0; j < n; ++j) {
    m.q(j) = 0.1 * (j + 1) + 1e-3 * static_cast<double>(sequence);
    m.dq(j) = -0.5 * j;
    m.ddq(j) = 3.0 + j;
    m.tau_ext(j) = -1.25 * (j + 1);
    m.energy_in(j) = 0.75 * j + 1e-4 * static_cast<double>(sequence);  // joint 0 may be exactly 0
  }
  return m;
}

PacketBytes Encode(const Message& m, PacketRole role = PacketRole::kLeader, Status status = Status::kOk) {
  PacketHeader h;
  h.role = role;
  h.status = status;
  h.echo_sequence = 41;
  h.echo_time = 0.5;
  h.echo_hold = 0.0013;
  PacketBytes b;
  EXPECT_EQ(EncodePacket(m, h, &b), Status::kOk);
  return b;
}

// Rewrites the checksum after an edit, so that only the edited field is wrong.
void Reseal(PacketBytes* b) {
  const std::uint32_t c = Crc32(b->data(), kPacketSize - 4);
  for (int i = 0; i < 4; ++i) (*b)[kPacketSize - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
}

TEST(Packet, Crc32IsTheIeeeCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
}

double DoubleAt(const PacketBytes& b, std::size_t off) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(b[off + i]) << (8 * i);
  double x;
  std::memcpy(&x, &bits, 8);
  return x;
}

TEST(Packet, LayoutIsLittleEndianAndFixed) {
  const Message m = MakeMessage(0x0102030405060708ull);
  const PacketBytes b = Encode(m);
  EXPECT_EQ(b.size(), 340u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "S4CL");
  EXPECT_EQ(b[4], 2);
  EXPECT_EQ(b[5], 0);  // version 2, little-endian
  EXPECT_EQ(b[6], 0);  // leader
  EXPECT_EQ(b[7], 4);  // joints
  for (int i = 0; i < 8; ++i) EXPECT_EQ(b[16 + i], 8 - i) << i;  // sequence, low byte first
  EXPECT_EQ(DoubleAt(b, 56), m.q(0));
  EXPECT_EQ(DoubleAt(b, 224 + 8 * 3), m.tau_ext(3));
  EXPECT_EQ(DoubleAt(b, 280 + 8 * 2), m.energy_in(2));
  for (int j = 4; j < kPacketJoints; ++j) {
    for (int i = 0; i < 8; ++i) EXPECT_EQ(b[56 + 8 * j + i], 0) << "unused joint " << j;
    for (int i = 0; i < 8; ++i) EXPECT_EQ(b[280 + 8 * j + i], 0) << "unused energy of joint " << j;
  }
  std::uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<std::uint32_t>(b[336 + i]) << (8 * i);
  EXPECT_EQ(crc, Crc32(b.data(), 336));
}

TEST(Packet, AnEmptyEnergyIsSentAsZeros) {
  Message m = MakeMessage(3);
  m.energy_in.resize(0);  // a sender without an observer
  const PacketBytes b = Encode(m);
  for (int j = 0; j < kPacketJoints; ++j) EXPECT_EQ(DoubleAt(b, 280 + 8 * j), 0.0) << j;
  PacketDecoder d(PacketRole::kLeader, 4);
  Message r;
  PacketHeader h;
  ASSERT_EQ(d.Decode(b.data(), b.size(), &r, &h), PacketVerdict::kAccepted);
  EXPECT_EQ(r.energy_in, JointVector::Zero(4));
}

TEST(Packet, RoundTripIsBitExact) {
  const Message m = MakeMessage(7);
  const PacketBytes b = Encode(m, PacketRole::kFollower, Status::kLinkLost);
  PacketDecoder d(PacketRole::kFollower, 4);
  Message r;
  PacketHeader h;
  ASSERT_EQ(d.Decode(b.data(), b.size(), &r, &h), PacketVerdict::kAccepted);
  EXPECT_EQ(r.sequence, 7u);
  EXPECT_EQ(r.t, m.t);
  EXPECT_EQ(r.q, m.q);
  EXPECT_EQ(r.dq, m.dq);
  EXPECT_EQ(r.ddq, m.ddq);
  EXPECT_EQ(r.tau_ext, m.tau_ext);
  EXPECT_EQ(r.energy_in, m.energy_in);
  EXPECT_EQ(h.status, Status::kLinkLost);
  EXPECT_EQ(h.echo_sequence, 41u);
  EXPECT_EQ(h.echo_time, 0.5);
  EXPECT_EQ(h.echo_hold, 0.0013);
  EXPECT_EQ(d.count(PacketVerdict::kAccepted), 1u);
  EXPECT_EQ(d.refused(), 0u);
}

TEST(Packet, EncoderRefusesMismatchedOrOversizedVectors) {
  Message m = MakeMessage(1, 8);
  PacketBytes b;
  EXPECT_EQ(EncodePacket(m, {}, &b), Status::kBadSize);
  m = MakeMessage(1, 4);
  m.dq.resize(3);
  EXPECT_EQ(EncodePacket(m, {}, &b), Status::kBadSize);
  m = MakeMessage(1, 4);
  m.energy_in.resize(3);
  EXPECT_EQ(EncodePacket(m, {}, &b), Status::kBadSize);
}

TEST(Packet, EachRefusalIsCountedByItsReason) {
  PacketDecoder d(PacketRole::kLeader, 4);
  Message r;
  PacketHeader h;
  const PacketBytes good = Encode(MakeMessage(10));
  const auto expect = [&](PacketBytes b, PacketVerdict v, std::size_t size = kPacketSize) {
    EXPECT_EQ(d.Decode(b.data(), size, &r, &h), v) << ToString(v);
    EXPECT_EQ(d.count(v), 1u) << ToString(v);
  };
  expect(good, PacketVerdict::kWrongSize, kPacketSize - 1);
  PacketBytes b = good;
  b[0] = 'X';
  Reseal(&b);
  expect(b, PacketVerdict::kWrongMagic);
  b = good;
  b[4] = 1;  // a version 1 sender's number on a packet of this size
  Reseal(&b);
  expect(b, PacketVerdict::kWrongVersion);
  b = good;
  b[100] ^= 0x10;  // a bit of q flipped in transit
  expect(b, PacketVerdict::kBadChecksum);
  expect(Encode(MakeMessage(10), PacketRole::kFollower), PacketVerdict::kWrongRole);
  expect(Encode(MakeMessage(10, 3)), PacketVerdict::kWrongJointCount);
  b = good;
  b[8] = 9;
  Reseal(&b);
  expect(b, PacketVerdict::kBadStatus);
  Message nan = MakeMessage(10);
  nan.tau_ext(2) = std::numeric_limits<double>::quiet_NaN();
  expect(Encode(nan), PacketVerdict::kNotFinite);
  Message negative = MakeMessage(10);
  negative.energy_in(3) = -1e-12;
  expect(Encode(negative), PacketVerdict::kNegativeEnergy);
  // An infinite energy is not finite before it is anything else.
  Message infinite = MakeMessage(10);
  infinite.energy_in(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(d.Decode(Encode(infinite).data(), kPacketSize, &r, &h), PacketVerdict::kNotFinite);
  // Nothing so far was applied: the message is still default.
  EXPECT_EQ(r.q.size(), 0);
  EXPECT_EQ(d.Decode(good.data(), good.size(), &r, &h), PacketVerdict::kAccepted);
  expect(good, PacketVerdict::kOldSequence);  // the same packet again
  EXPECT_EQ(d.refused(), 11u);
}

TEST(Packet, NewestWins) {
  PacketDecoder d(PacketRole::kLeader, 4);
  Message r;
  PacketHeader h;
  for (std::uint64_t s : {5, 3, 5, 6, 4, 9})
    d.Decode(Encode(MakeMessage(s)).data(), kPacketSize, &r, &h);
  EXPECT_EQ(d.count(PacketVerdict::kAccepted), 3u);     // 5, 6, 9
  EXPECT_EQ(d.count(PacketVerdict::kOldSequence), 3u);  // 3, 5 again, 4
  EXPECT_EQ(r.sequence, 9u);
  EXPECT_EQ(d.newest_sequence(), 9u);
  d.ResetSequence();  // a restarted peer counts from 1 again
  EXPECT_EQ(d.Decode(Encode(MakeMessage(1)).data(), kPacketSize, &r, &h), PacketVerdict::kAccepted);
}

// A million datagrams: a third pure noise of random length, two thirds packets of a new sequence
// with random damage (bit flips, byte overwrites, truncation or extension), each followed by
// the undamaged packet. No damaged datagram may be accepted unless the damage changed nothing,
// and every undamaged one must be (none of them is older than what was accepted).
// Then well-sealed packets with random field values (role, joint count, status, sequence, bit
// patterns of the doubles, NaN and infinity among them): whatever is accepted is valid.
TEST(Packet, FuzzAcceptsNothingInvalid) {
  std::mt19937_64 rng(20261215);
  PacketDecoder d(PacketRole::kLeader, 4);
  Message r;
  PacketHeader h;
  std::vector<std::uint8_t> buf(512);
  std::uint64_t sequence = 0, fed = 0, accepted_damaged = 0, refused_good = 0;
  constexpr std::uint64_t kDatagrams = 1000000;
  while (fed < kDatagrams) {
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      const std::size_t n = rng() % buf.size();
      for (std::size_t i = 0; i < n; ++i) buf[i] = static_cast<std::uint8_t>(rng());
      if (d.Decode(buf.data(), n, &r, &h) == PacketVerdict::kAccepted) ++accepted_damaged;
      ++fed;
      continue;
    }
    const PacketBytes good = Encode(MakeMessage(++sequence));
    std::memcpy(buf.data(), good.data(), kPacketSize);
    std::size_t n = kPacketSize;
    switch (rng() % 3) {
      case 0:
        for (int k = 1 + static_cast<int>(rng() % 8); k > 0; --k) buf[rng() % kPacketSize] ^= 1u << (rng() % 8);
        break;
      case 1:
        for (int k = 1 + static_cast<int>(rng() % 4); k > 0; --k) buf[rng() % kPacketSize] = static_cast<std::uint8_t>(rng());
        break;
      default:
        n = rng() % buf.size();
        for (std::size_t i = kPacketSize; i < n; ++i) buf[i] = static_cast<std::uint8_t>(rng());
        break;
    }
    const bool unchanged = n == kPacketSize && std::memcmp(buf.data(), good.data(), kPacketSize) == 0;
    const PacketVerdict v = d.Decode(buf.data(), n, &r, &h);
    if (v == PacketVerdict::kAccepted && !unchanged) ++accepted_damaged;
    if (!unchanged && v != PacketVerdict::kAccepted) {
      if (d.Decode(good.data(), kPacketSize, &r, &h) != PacketVerdict::kAccepted) ++refused_good;
      ++fed;
    }
    ++fed;
  }
  EXPECT_EQ(accepted_damaged, 0u);
  EXPECT_EQ(refused_good, 0u);
  std::uint64_t counted = 0;
  for (int v = 0; v < static_cast<int>(PacketVerdict::kCount); ++v) counted += d.count(static_cast<PacketVerdict>(v));
  EXPECT_EQ(counted, fed);
  EXPECT_GE(fed, kDatagrams);
  EXPECT_GT(d.count(PacketVerdict::kBadChecksum), 100000u);
  EXPECT_GT(d.count(PacketVerdict::kWrongSize), 100000u);

  PacketDecoder sealed(PacketRole::kLeader, 4);
  std::uint64_t newest = 0, invalid_accepted = 0;
  constexpr int kSealed = 200000;
  for (int i = 0; i < kSealed; ++i) {
    // A restarted peer now and then, so that valid packets keep being accepted (the newest
    // sequence would otherwise soon reach the top of the range and refuse nearly all).
    if (i % 1000 == 0) {
      sealed.ResetSequence();
      newest = 0;
    }
    PacketBytes b = Encode(MakeMessage(1 + rng() % 1000));
    if (rng() % 2) b[6] = static_cast<std::uint8_t>(rng() % 3);
    if (rng() % 2) b[7] = static_cast<std::uint8_t>(rng() % 9);
    if (rng() % 2) b[8] = static_cast<std::uint8_t>(rng() % 8);
    for (int k = static_cast<int>(rng() % 3); k > 0; --k) {
      const std::size_t off = 24 + 8 * (rng() % 39);  // one of the doubles (or the echo's sequence)
      const std::uint64_t pattern = rng() % 4 == 0 ? 0x7FF0000000000000ull | (rng() % 2) : rng();
      for (int j = 0; j < 8; ++j) b[off + j] = static_cast<std::uint8_t>(pattern >> (8 * j));
    }
    Reseal(&b);
    if (sealed.Decode(b.data(), b.size(), &r, &h) != PacketVerdict::kAccepted) continue;
    bool valid = b[6] == 0 && b[7] == 4 && h.status <= Status::kFault && r.sequence > newest && std::isfinite(r.t) &&
                 std::isfinite(h.echo_time) && std::isfinite(h.echo_hold);
    for (const JointVector* v : {&r.q, &r.dq, &r.ddq, &r.tau_ext, &r.energy_in})
      valid = valid && v->size() == 4 && v->allFinite();
    valid = valid && (r.energy_in.array() >= 0.0).all();
    if (!valid) ++invalid_accepted;
    newest = r.sequence;
  }
  EXPECT_EQ(invalid_accepted, 0u);
  EXPECT_GT(sealed.count(PacketVerdict::kWrongRole), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kWrongJointCount), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kBadStatus), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kNotFinite), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kNegativeEnergy), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kOldSequence), 1000u);
  EXPECT_GT(sealed.count(PacketVerdict::kAccepted), 1000u);
  std::printf("fuzz, sealed packets with random fields: %d; accepted %llu, refused role %llu, joints %llu, status %llu, "
              "non-finite %llu, negative energy %llu, old %llu\n",
              kSealed, static_cast<unsigned long long>(sealed.count(PacketVerdict::kAccepted)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kWrongRole)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kWrongJointCount)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kBadStatus)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kNotFinite)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kNegativeEnergy)),
              static_cast<unsigned long long>(sealed.count(PacketVerdict::kOldSequence)));
  std::printf("fuzz: %llu datagrams; accepted %llu; refused: size %llu, magic %llu, version %llu, checksum %llu, "
              "role %llu, joints %llu, status %llu, non-finite %llu, negative energy %llu, old %llu\n",
              static_cast<unsigned long long>(fed), static_cast<unsigned long long>(d.count(PacketVerdict::kAccepted)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kWrongSize)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kWrongMagic)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kWrongVersion)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kBadChecksum)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kWrongRole)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kWrongJointCount)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kBadStatus)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kNotFinite)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kNegativeEnergy)),
              static_cast<unsigned long long>(d.count(PacketVerdict::kOldSequence)));
}

}  // namespace
}  // namespace s4c::hw
