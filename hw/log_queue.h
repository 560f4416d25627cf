#pragma once
// Getting a log out of the real-time thread without blocking it: a single-producer
// single-consumer ring of fixed-size records (the real-time thread pushes, one writer thread
// pops), and a LogWriter whose own thread drains it into a CSV file.
//
// The ring is lock-free and wait-free for both sides: each side owns one index (the producer
// the head, the consumer the tail), publishes it with a release store and reads the other's
// with an acquire load, so a record's bytes are visible before the index that hands it over.
// The two indices sit on separate cache lines, so the sides do not invalidate each other's
// line on every push; each side also caches the other's index and rereads it only when the
// ring looks full (producer) or empty (consumer). Indices count up forever (64 bits: 2^64
// records at 500 Hz is longer than the arm will exist) and are masked into a power-of-two ring.
//
// When the ring is full, Push refuses the record and counts it: the real-time thread never
// waits for the disk.

#include <s4c/controller/common.h>
#include <s4c/controller/io/atomic_file.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace s4c::hw {

/// Keeps the two sides' indices on different cache lines (x86-64 and most ARM: 64 bytes).
inline constexpr std::size_t kCacheLine = 64;

/// Single-producer single-consumer ring of trivially copyable records. Push from one thread,
/// Pop from one other thread; both are real-time safe (no allocation, no lock, no system call).
template <class T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "records are copied as bytes");

 public:
  /// `capacity` records, a power of two >= 2; throws ConfigError otherwise. Allocates the ring.
  explicit SpscQueue(std::size_t capacity)
      : capacity_(CheckedCapacity(capacity)), mask_(capacity - 1), slots_(new T[capacity]) {}

  /// Producer: copies `record` in; false (and one more dropped()) when the ring is full.
  bool Push(const T& record) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ >= capacity_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= capacity_) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & mask_] = record;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: the oldest record into `out`; false when the ring is empty.
  bool Pop(T* out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    *out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return capacity_; }
  /// Records refused because the ring was full (any thread may read it).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Records pushed so far (any thread; a snapshot).
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }

 private:
  static std::size_t CheckedCapacity(std::size_t c) {
    if (c < 2 || (c & (c - 1)) != 0)
      throw ConfigError("log queue: capacity: expected a power of two >= 2, found " + std::to_string(c));
    return c;
  }

  const std::size_t capacity_;
  const std::uint64_t mask_;
  const std::unique_ptr<T[]> slots_;
  // Producer's line: its index, its copy of the consumer's, its drop count.
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};
  std::uint64_t cached_tail_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer's line.
  alignas(kCacheLine) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t cached_head_ = 0;
};

/// One row of a log: up to kMaxValues numbers. The door rehearsal's 4-joint leader logs 68
/// (the hand's pose, target and force and the passivity observer's four energies per joint
/// besides the side's own); 96 leaves room for a 7-joint side with the sim's truth (95) at
/// 13 MB for the default queue.
struct LogRecord {
  static constexpr int kMaxValues = 96;
  int count = 0;
  std::array<double, kMaxValues> values;
};

/// What a LogWriter did.
struct LogWriterReport {
  std::uint64_t written = 0;   ///< rows in the file (after the header)
  std::uint64_t dropped = 0;   ///< rows refused because the queue was full
  std::uint64_t refused = 0;   ///< rows refused because their column count was wrong
};

/// Drains a queue of LogRecords into a CSV file from a thread of its own. Construct it (and so
/// start its thread) before the real-time thread raises its own priority and pins itself: the
/// writer's thread inherits its creator's scheduling, and must stay an ordinary one.
class LogWriter {
 public:
  /// Creates `path`'s temporary (io/atomic_file.h: the file appears under its name only once
  /// Close has written all of it) and writes the header (the column names, comma-separated). Throws
  /// ConfigError naming the file when it cannot be created, when there are no columns or more
  /// than LogRecord::kMaxValues, or on a capacity that is not a power of two.
  LogWriter(std::string path, std::vector<std::string> columns, std::size_t capacity = 1u << 14);
  /// Closes if Close() was not called; a write error is then printed to stderr (a destructor
  /// cannot throw).
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Producer (one thread): queues one row of `count` values. False when the queue is full
  /// (counted as dropped) or `count` differs from the header's columns (counted as refused).
  /// Real-time safe.
  bool Push(const double* values, int count) noexcept;
  bool Push(const LogRecord& record) noexcept;

  /// Waits until every queued row is written, stops the thread, then flushes, syncs and renames
  /// the file into place. Throws Error naming the file and the system's reason when any write,
  /// the flush, the sync or the close failed (a full disk is an error, not a short log; the
  /// partial file is removed). Idempotent.
  LogWriterReport Close();

  const std::string& path() const noexcept { return path_; }
  std::size_t columns() const noexcept { return columns_; }
  /// Rows written so far (the writer's thread updates it).
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const noexcept { return queue_.dropped(); }
  std::uint64_t refused() const noexcept { return refused_.load(std::memory_order_relaxed); }

 private:
  void Drain();
  bool WriteRow(const LogRecord& r);

  std::string path_;
  std::size_t columns_;
  SpscQueue<LogRecord> queue_;
  std::unique_ptr<AtomicFile> out_;
  std::FILE* file_ = nullptr;  // out_'s stream, written by the writer's thread only
  std::vector<char> line_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0}, refused_{0};
  int error_ = 0;             // errno of the first failed write (writer's thread until joined)
  std::uint64_t error_row_ = 0;
  bool closed_ = false;
  std::thread thread_;
};

}  // namespace s4c::hw
