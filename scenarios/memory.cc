#include <s4c/scenarios/memory.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace s4c::scenarios {
namespace {

std::string Mb(std::size_t bytes) { return bytes ? std::to_string((bytes + 500000) / 1000000) + " MB" : "an unknown amount"; }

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

}  // namespace s4c::scenarios
