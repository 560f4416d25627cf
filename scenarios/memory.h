#pragma once
// What the process uses and what the machine has, for the message a run gives when it runs out of
// memory (instead of a bare std::bad_alloc) and for the memory checks of the tests.

#include <s4c/controller/run/log.h>

#include <cstddef>
#include <functional>
#include <string>

namespace s4c::scenarios {

/// Peak resident set size of this process so far [bytes] (getrusage), 0 if unknown.
std::size_t PeakResidentBytes();
/// Resident set size of this process now [bytes] (/proc/self/statm), 0 if unknown.
std::size_t ResidentBytes();
/// Physical memory of the machine, and what the kernel reports as available now (MemAvailable)
/// [bytes]; 0 if unknown.
std::size_t PhysicalMemoryBytes();
std::size_t AvailableMemoryBytes();

/// "out of memory while <what> (peak resident N MB; this machine has T MB, A MB available)",
/// plus what to change.
std::string OutOfMemoryMessage(const std::string& what);

// Up-front bounds for run logs. A log's size is known before the run (rows x columns x 8 bytes),
// so a run that would not fit is refused before it allocates or writes, naming the run, its
// duration, the estimate and what the machine has, instead of failing hours in with
// std::bad_alloc or a full disk.

/// What the machine has for a run's log [bytes]; 0 where unknown (nothing is refused on an
/// unknown).
struct MachineRoom {
  std::size_t memory_available = 0;  ///< MemAvailable (/proc/meminfo)
  std::size_t disk_free = 0;         ///< free space of the spill folder for an unprivileged user (statvfs)
};
/// MemAvailable, and the free space of `spill_dir` (ignored when empty).
MachineRoom ProbeMachineRoom(const std::string& spill_dir);
/// Tests: makes ProbeMachineRoom return `probe(spill_dir)` instead; an empty function restores
/// the machine's. Not thread safe; configure time only.
void SetMachineRoomProbe(std::function<MachineRoom(const std::string&)> probe);

/// An in-memory log is refused when its rows plus the copies its readers make exceed this share
/// of MemAvailable: MuJoCo, the models, the renderer and the OS need the rest.
constexpr double kLogMemoryShare = 0.8;
/// Bytes in memory counted per byte of an in-memory log: the log, and as much again for what its
/// readers copy out of it (scoring reads each channel back as a matrix of its own). Measured,
/// `s4c evaluate` grows by 1.0x its trial log at the peak (docs/benchmarks.md); 2x leaves room
/// for a reader that copies every channel at once.
constexpr double kLogReadBackFactor = 2.0;
/// A spilling log is refused when its file would take more than this share of the spill
/// folder's free space: a run must not fill the disk other programs (and its own reports) need.
constexpr double kSpillDiskShare = 0.8;

/// While one is alive, ReserveLog and ReserveSpillingLog count `workers` logs of the size asked
/// for alive at once (the workers of a parallel command, scenarios/jobs.h, each hold one): the
/// refusal comes before the run rather than as std::bad_alloc when the workers' logs together
/// do not fit. Scoped; not nested across threads (the job runner makes one).
class ConcurrentLogs {
 public:
  explicit ConcurrentLogs(int workers);
  ~ConcurrentLogs();
  ConcurrentLogs(const ConcurrentLogs&) = delete;
  ConcurrentLogs& operator=(const ConcurrentLogs&) = delete;
  /// The count in force: 1 outside any ConcurrentLogs.
  static int Current();

 private:
  int previous_;
};

/// The spill folder Log::ReserveSpilling uses for `dir`: `dir`, else $TMPDIR, else /tmp.
std::string SpillFolder(const std::string& dir);
/// "" if a log of `row_bytes` per row and `rows` rows fits `room`; else the refusal: "<run>:
/// <duration> s needs an estimated N MB of memory (rows x columns x 8 bytes, x2 for reading it
/// back); this machine has M MB available ..." `chunk_rows` 0: in memory; otherwise spilled
/// to `spill_folder` in chunks of that many rows (the disk holds every row, memory one chunk).
/// `workers`: logs of this size alive at once (their memory and disk add up).
std::string LogFitsMessage(const std::string& run, double duration, std::size_t rows, std::size_t row_bytes,
                           std::size_t chunk_rows, const std::string& spill_folder, const MachineRoom& room,
                           int workers = 1);

/// log->Reserve(rows), unless LogFitsMessage refuses it on this machine (for
/// ConcurrentLogs::Current() such logs): then throws
/// ConfigError with the refusal, before anything is allocated. `run` names the run for the
/// message ("evaluate free_motion: trial 2c-DC m0 t1"), `duration` its simulated length [s].
void ReserveLog(Log* log, std::size_t rows, const std::string& run, double duration);
/// log->ReserveSpilling(rows, chunk_rows, dir) after the same check for its disk and chunk.
void ReserveSpillingLog(Log* log, std::size_t rows, const std::string& run, double duration,
                        std::size_t chunk_rows = Log::kDefaultChunkRows, const std::string& dir = "");

}  // namespace s4c::scenarios
