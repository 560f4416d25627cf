#include <s4c/hw/impairment.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace s4c::hw {

namespace {

// std::push_heap keeps the largest first; the queue wants the earliest due.
template <class K>
bool Later(const K& a, const K& b) {
  return a.due != b.due ? a.due > b.due : a.order > b.order;
}

std::mt19937_64 Seeded(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                  static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  return std::mt19937_64(s);
}

}  // namespace

void ImpairmentConfig::Validate(const std::string& where) const {
  const auto time = [&](const double& v, const char* name) {
    if (!std::isfinite(v) || v < 0.0)
      throw FieldError(&v, where + ": " + name, "expected a time >= 0 [s], found " + FormatNumber(v));
  };
  time(delay, "delay");
  time(jitter, "jitter");
  time(reorder_delay, "reorder_delay");
  if (delay + jitter + reorder_delay > kMaxDelay)
    throw FieldError(&delay, where + ": delay",
                     "delay + jitter + reorder_delay of " + FormatNumber(delay + jitter + reorder_delay) +
                         " s exceeds " + FormatNumber(kMaxDelay) + " s");
  const auto probability = [&](const double& v, const char* name) {
    if (!(v >= 0.0) || !(v <= 1.0))
      throw FieldError(&v, where + ": " + name, "expected a probability in 0..1, found " + FormatNumber(v));
  };
  probability(duplicate, "duplicate");
  probability(reorder, "reorder");
  probability(corrupt, "corrupt");
  if (!(loss >= 0.0) || !(loss < 1.0))
    throw FieldError(&loss, where + ": loss", "expected 0 <= loss < 1, found " + FormatNumber(loss));
  if (corrupt_bits < 1 || corrupt_bits > kMaxCorruptBits)
    throw FieldError(&corrupt_bits, where + ": corrupt_bits",
                     "expected 1.." + std::to_string(kMaxCorruptBits) + ", found " + std::to_string(corrupt_bits));
}

Impairment::Impairment(const ImpairmentConfig& config, std::uint64_t stream, const std::string& where)
    : config_(config), rng_(Seeded(config.seed, stream)) {
  config.Validate(where);
  slots_.resize(kCapacity);
  free_.reserve(kCapacity);
  for (int i = kCapacity - 1; i >= 0; --i) free_.push_back(i);
  heap_.reserve(kCapacity);
}

bool Impairment::Queue(const Datagram& d) noexcept {
  if (free_.empty()) {
    ++counters_.overflow;
    return false;
  }
  const int slot = free_.back();
  free_.pop_back();
  Datagram& s = slots_[static_cast<std::size_t>(slot)];
  s.due = d.due;
  s.offered = d.offered;
  s.size = d.size;
  std::memcpy(s.bytes.data(), d.bytes.data(), d.size);
  heap_.push_back(Key{d.due, order_++, slot});  // capacity reserved: never allocates
  std::push_heap(heap_.begin(), heap_.end(), Later<Key>);
  return true;
}

ImpairmentDecision Impairment::Offer(const std::uint8_t* data, std::size_t size, double now) noexcept {
  ImpairmentDecision d;
  if (size > kMaxDatagram) {
    ++counters_.oversize;
    d.lost = true;
    return d;
  }
  ++counters_.received;
  // Each probability is drawn only when it is set, so that a direction without an impairment
  // draws nothing for it and the others keep their sequence.
  if (config_.loss > 0.0 && uniform_(rng_) < config_.loss) {
    ++counters_.lost;
    d.lost = true;
    return d;
  }
  Datagram& g = scratch_;
  g.size = size;
  g.offered = now;
  if (size) std::memcpy(g.bytes.data(), data, size);
  if (config_.corrupt > 0.0 && size > 0 && uniform_(rng_) < config_.corrupt) {
    const std::size_t bits = size * 8;
    const int k = static_cast<int>(
        std::min<std::size_t>(bits, 1 + rng_() % static_cast<std::uint64_t>(config_.corrupt_bits)));
    std::array<std::size_t, kMaxCorruptBits> at{};
    for (int i = 0; i < k;) {
      const std::size_t bit = static_cast<std::size_t>(rng_() % bits);
      // Distinct positions: flipping a bit twice would undo the damage.
      if (std::find(at.begin(), at.begin() + i, bit) != at.begin() + i) continue;
      at[static_cast<std::size_t>(i++)] = bit;
      g.bytes[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    }
    d.flipped_bits = k;
    ++counters_.corrupted;
  }
  double due = now + config_.delay + (config_.jitter > 0.0 ? config_.jitter * uniform_(rng_) : 0.0);
  if (config_.reorder > 0.0 && uniform_(rng_) < config_.reorder) {
    due += config_.reorder_delay;
    d.reordered = true;
    ++counters_.reordered;
  } else {
    due = std::max(due, last_due_);
    last_due_ = due;
  }
  d.due = due;
  g.due = due;
  d.duplicated = config_.duplicate > 0.0 && uniform_(rng_) < config_.duplicate;
  Queue(g);
  if (d.duplicated) {
    ++counters_.duplicated;
    Queue(g);
  }
  return d;
}

double Impairment::NextDue() const noexcept {
  return heap_.empty() ? std::numeric_limits<double>::infinity() : heap_.front().due;
}

bool Impairment::Pop(double now, Datagram* out) noexcept {
  if (heap_.empty() || heap_.front().due > now) return false;
  std::pop_heap(heap_.begin(), heap_.end(), Later<Key>);
  const int slot = heap_.back().slot;
  heap_.pop_back();
  const Datagram& s = slots_[static_cast<std::size_t>(slot)];
  out->due = s.due;
  out->offered = s.offered;
  out->size = s.size;
  std::memcpy(out->bytes.data(), s.bytes.data(), s.size);
  free_.push_back(slot);  // capacity reserved: never allocates
  ++counters_.forwarded;
  return true;
}

}  // namespace s4c::hw
