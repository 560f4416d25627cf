#include <s4c/hw/packet.h>

#include <cmath>
#include <cstring>

namespace s4c::hw {

namespace {

constexpr std::size_t kQ = 56, kDq = kQ + 8 * kPacketJoints, kDdq = kDq + 8 * kPacketJoints,
                      kTau = kDdq + 8 * kPacketJoints, kEnergy = kTau + 8 * kPacketJoints,
                      kCrc = kEnergy + 8 * kPacketJoints;
static_assert(kCrc + 4 == kPacketSize, "the layout in packet.h");

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

// Byte order is written out, so the wire format does not depend on the host's.
void PutU(std::uint8_t* p, std::uint64_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t GetU(const std::uint8_t* p, int bytes) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
void PutF(std::uint8_t* p, double x) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  PutU(p, bits, 8);
}
double GetF(const std::uint8_t* p) noexcept {
  const std::uint64_t bits = GetU(p, 8);
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

}  // namespace

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Status EncodePacket(const Message& m, const PacketHeader& h, PacketBytes* out) noexcept {
  const Eigen::Index n = m.q.size();
  if (n < 1 || n > kPacketJoints || m.dq.size() != n || m.ddq.size() != n || m.tau_ext.size() != n ||
      (m.energy_in.size() != n && m.energy_in.size() != 0))
    return Status::kBadSize;
  const bool has_energy = m.energy_in.size() == n;
  std::uint8_t* p = out->data();
  out->fill(0);
  PutU(p + 0, kPacketMagic, 4);
  PutU(p + 4, kPacketVersion, 2);
  p[6] = static_cast<std::uint8_t>(h.role);
  p[7] = static_cast<std::uint8_t>(n);
  p[8] = static_cast<std::uint8_t>(h.status);
  PutU(p + 16, m.sequence, 8);
  PutF(p + 24, m.t);
  PutU(p + 32, h.echo_sequence, 8);
  PutF(p + 40, h.echo_time);
  PutF(p + 48, h.echo_hold);
  for (Eigen::Index j = 0; j < n; ++j) {
    PutF(p + kQ + 8 * j, m.q(j));
    PutF(p + kDq + 8 * j, m.dq(j));
    PutF(p + kDdq + 8 * j, m.ddq(j));
    PutF(p + kTau + 8 * j, m.tau_ext(j));
    PutF(p + kEnergy + 8 * j, has_energy ? m.energy_in(j) : 0.0);
  }
  PutU(p + kCrc, Crc32(p, kCrc), 4);
  return Status::kOk;
}

const char* ToString(PacketVerdict v) noexcept {
  switch (v) {
    case PacketVerdict::kAccepted: return "accepted";
    case PacketVerdict::kWrongSize: return "wrong size";
    case PacketVerdict::kWrongMagic: return "wrong magic";
    case PacketVerdict::kWrongVersion: return "wrong version";
    case PacketVerdict::kBadChecksum: return "bad checksum";
    case PacketVerdict::kWrongRole: return "wrong role";
    case PacketVerdict::kWrongJointCount: return "wrong joint count";
    case PacketVerdict::kBadStatus: return "bad status";
    case PacketVerdict::kNotFinite: return "non-finite value";
    case PacketVerdict::kNegativeEnergy: return "negative energy";
    case PacketVerdict::kOldSequence: return "old or repeated sequence";
    case PacketVerdict::kCount: break;
  }
  return "unknown";
}

PacketDecoder::PacketDecoder(PacketRole peer_role, int joints) noexcept : peer_role_(peer_role), joints_(joints) {}

std::uint64_t PacketDecoder::refused() const noexcept {
  std::uint64_t n = 0;
  for (int v = 1; v < static_cast<int>(PacketVerdict::kCount); ++v) n += counts_[v];
  return n;
}

PacketVerdict PacketDecoder::Decode(const std::uint8_t* p, std::size_t size, Message* m, PacketHeader* h) noexcept {
  const auto verdict = [&] {
    if (size != kPacketSize || p == nullptr) return PacketVerdict::kWrongSize;
    if (GetU(p, 4) != kPacketMagic) return PacketVerdict::kWrongMagic;
    if (GetU(p + 4, 2) != kPacketVersion) return PacketVerdict::kWrongVersion;
    if (GetU(p + kCrc, 4) != Crc32(p, kCrc)) return PacketVerdict::kBadChecksum;
    if (p[6] != static_cast<std::uint8_t>(peer_role_)) return PacketVerdict::kWrongRole;
    if (p[7] != joints_ || joints_ < 1 || joints_ > kPacketJoints) return PacketVerdict::kWrongJointCount;
    if (p[8] > static_cast<std::uint8_t>(Status::kFault)) return PacketVerdict::kBadStatus;
    for (std::size_t off = 24; off < kCrc; off += 8) {
      if (off == 32) continue;  // the echoed sequence is an integer
      if (!std::isfinite(GetF(p + off))) return PacketVerdict::kNotFinite;
    }
    for (std::size_t off = kEnergy; off < kCrc; off += 8)
      if (GetF(p + off) < 0.0) return PacketVerdict::kNegativeEnergy;
    if (GetU(p + 16, 8) <= newest_ && !restart_allowed_) return PacketVerdict::kOldSequence;
    return PacketVerdict::kAccepted;
  }();
  if (verdict == PacketVerdict::kAccepted && GetU(p + 16, 8) <= newest_) ++restarts_;
  ++counts_[static_cast<int>(verdict)];
  if (verdict != PacketVerdict::kAccepted) return verdict;
  newest_ = GetU(p + 16, 8);
  m->sequence = newest_;
  m->t = GetF(p + 24);
  for (JointVector* v : {&m->q, &m->dq, &m->ddq, &m->tau_ext, &m->energy_in}) v->resize(joints_);
  for (int j = 0; j < joints_; ++j) {
    m->q(j) = GetF(p + kQ + 8 * j);
    m->dq(j) = GetF(p + kDq + 8 * j);
    m->ddq(j) = GetF(p + kDdq + 8 * j);
    m->tau_ext(j) = GetF(p + kTau + 8 * j);
    m->energy_in(j) = GetF(p + kEnergy + 8 * j);
  }
  h->role = peer_role_;
  h->status = static_cast<Status>(p[8]);
  h->echo_sequence = GetU(p + 32, 8);
  h->echo_time = GetF(p + 40);
  h->echo_hold = GetF(p + 48);
  m->status = h->status;
  m->echo_sequence = h->echo_sequence;
  m->echo_t = h->echo_time;
  m->echo_hold = h->echo_hold;
  return PacketVerdict::kAccepted;
}

}  // namespace s4c::hw
