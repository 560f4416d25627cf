#include <s4c/scenarios/memory.h>

#include <s4c/controller/common.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cstdlib>
#include <utility>

namespace s4c::scenarios {
namespace {

std::string Mb(std::size_t bytes) { return bytes ? std::to_string((bytes + 500000) / 1000000) + " MB" : "an unknown amount"; }

std::function<MachineRoom(const std::string&)>& RoomProbe() {
  static std::function<MachineRoom(const std::string&)> probe;
  return probe;
}

std::atomic<int> g_concurrent_logs{1};

std::size_t RowBytes(const Log& log) {
  std::size_t columns = 0;
  for (int c = 0; c < log.channel_count(); ++c) columns += static_cast<std::size_t>(log.width(c));
  return columns * sizeof(double);
}

std::string Megabytes(double bytes) {
  char b[64];
  std::snprintf(b, sizeof b, "%.0f MB", bytes / 1e6);
  return b;
}

}  // namespace

std::size_t PeakResidentBytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

std::size_t ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  if (!(in >> pages >> resident)) return 0;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::size_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(size) : 0;
}

std::size_t AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

std::string OutOfMemoryMessage(const std::string& what) {
  // Run logs stream to disk in chunks, so what is left in proportion to duration is what the
  // scoring keeps (the selected rows of two channels) and the in-memory logs of identification,
  // replay and the transparency trials: a shorter --duration, fewer trials or controllers help.
  return "out of memory while " + what + " (peak resident " + Mb(PeakResidentBytes()) + "; this machine has " +
         Mb(PhysicalMemoryBytes()) + ", " + Mb(AvailableMemoryBytes()) +
         " available now); shorten --duration, run fewer trials or controllers, or free memory";
}

MachineRoom ProbeMachineRoom(const std::string& spill_dir) {
  if (RoomProbe()) return RoomProbe()(spill_dir);
  MachineRoom room;
  room.memory_available = AvailableMemoryBytes();
  struct statvfs fs {};
  if (!spill_dir.empty() && ::statvfs(spill_dir.c_str(), &fs) == 0)
    room.disk_free = static_cast<std::size_t>(fs.f_bavail) * static_cast<std::size_t>(fs.f_frsize);
  return room;
}

void SetMachineRoomProbe(std::function<MachineRoom(const std::string&)> probe) { RoomProbe() = std::move(probe); }

ConcurrentLogs::ConcurrentLogs(int workers) : previous_(g_concurrent_logs.exchange(std::max(1, workers))) {}
ConcurrentLogs::~ConcurrentLogs() { g_concurrent_logs = previous_; }
int ConcurrentLogs::Current() { return g_concurrent_logs; }

std::string SpillFolder(const std::string& dir) {
  if (!dir.empty()) return dir;
  const char* tmp = std::getenv("TMPDIR");
  return tmp && *tmp ? std::string(tmp) : std::string("/tmp");
}

std::string LogFitsMessage(const std::string& run, double duration, std::size_t rows, std::size_t row_bytes,
                           std::size_t chunk_rows, const std::string& spill_folder, const MachineRoom& room,
                           int workers) {
  const bool spills = chunk_rows > 0 && rows > chunk_rows;
  const double n = std::max(1, workers);
  const double all = n * static_cast<double>(rows) * static_cast<double>(row_bytes);
  const double memory =
      n * kLogReadBackFactor * (spills ? static_cast<double>(chunk_rows) * static_cast<double>(row_bytes) : all / n);
  char d[64];
  std::snprintf(d, sizeof d, "%.6g s", duration);
  const std::string what = run + ": " + d + " (" + std::to_string(rows) + " log rows of " + std::to_string(row_bytes) +
                           " bytes" + (workers > 1 ? ", x" + std::to_string(workers) + " for the workers running at once (-j)" : "") + ")";
  if (room.memory_available > 0 && memory > kLogMemoryShare * static_cast<double>(room.memory_available))
    return what + " needs an estimated " + Megabytes(memory) + " of memory (" +
           (spills ? "one chunk of rows" : "rows x columns x 8 bytes") + ", x" + std::to_string(static_cast<int>(kLogReadBackFactor)) +
           " for reading it back); this machine has " + Megabytes(static_cast<double>(room.memory_available)) +
           " available (MemAvailable) and a run may use " + std::to_string(static_cast<int>(100 * kLogMemoryShare)) +
           " % of it; shorten --duration" + std::string(workers > 1 ? ", run fewer workers (-j)" : "") + " or free memory";
  if (spills && room.disk_free > 0 && all > kSpillDiskShare * static_cast<double>(room.disk_free))
    return what + " needs an estimated " + Megabytes(all) + " of disk for its spilled log (rows x columns x 8 bytes) in " +
           spill_folder + ", which has " + Megabytes(static_cast<double>(room.disk_free)) + " free and a run may fill " +
           std::to_string(static_cast<int>(100 * kSpillDiskShare)) + " % of it; shorten --duration or set TMPDIR to a folder with room";
  return "";
}

void ReserveLog(Log* log, std::size_t rows, const std::string& run, double duration) {
  const std::string refused =
      LogFitsMessage(run, duration, rows, RowBytes(*log), 0, "", ProbeMachineRoom(""), ConcurrentLogs::Current());
  if (!refused.empty()) throw ConfigError(refused);
  log->Reserve(rows);
}

void ReserveSpillingLog(Log* log, std::size_t rows, const std::string& run, double duration, std::size_t chunk_rows,
                        const std::string& dir) {
  const std::string folder = SpillFolder(dir);
  const std::string refused = LogFitsMessage(run, duration, rows, RowBytes(*log), chunk_rows, folder, ProbeMachineRoom(folder),
                                             ConcurrentLogs::Current());
  if (!refused.empty()) throw ConfigError(refused);
  log->ReserveSpilling(rows, chunk_rows, dir);
}

}  // namespace s4c::scenarios
