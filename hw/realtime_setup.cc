#include <s4c/hw/realtime_setup.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace s4c::hw {

namespace {

// Touches every page of a stack frame of `bytes`, so that the pages exist (and, after
// mlockall(MCL_FUTURE), stay) before the first cycle needs them.
__attribute__((noinline)) void PrefaultStack() {
  constexpr std::size_t kBytes = RealTimeSetup::kStackPrefault;
  unsigned char frame[kBytes];
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < kBytes; i += page) frame[i] = 0;
  frame[kBytes - 1] = 0;
  asm volatile("" : : "r"(frame) : "memory");  // the stores must happen
}

std::string ErrnoText(int e) { return std::strerror(e); }

}  // namespace

int LastAllowedCpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) return -1;
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu)
    if (CPU_ISSET(cpu, &set)) return cpu;
  return -1;
}

RealTimeSetup::RealTimeSetup(const RealTimeConfig& config) : config_(config) { config_.Validate(); }

RealTimeReport RealTimeSetup::Apply(std::FILE* warnings) const {
  RealTimeReport r;
  std::vector<std::string> grant;  // how to grant what was refused, one hint per kind

  // 1. The CPU.
  const int last = LastAllowedCpu();
  const int cpu = config_.cpu >= 0 ? config_.cpu : last;
  if (cpu < 0) {
    r.refused.push_back("pinning: the thread's CPU mask could not be read");
  } else {
    int e = EINVAL;
    if (cpu < CPU_SETSIZE) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    }
    if (e == 0) {
      r.cpu = cpu;
    } else {
      r.refused.push_back("pinning to CPU " + std::to_string(cpu) + ": " + ErrnoText(e));
      grant.push_back("set realtime.cpu to one this process may use (" +
                      (last >= 0 ? "0.." + std::to_string(last) : std::string("none readable")) + ", or -1: the last)");
    }
  }

  // 2. The memory.
  if (config_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      const int e = errno;
      r.refused.push_back("mlockall: " + ErrnoText(e));
      grant.push_back("raise the memlock limit (`<user> - memlock unlimited` in /etc/security/limits.conf, "
                      "or ulimit -l unlimited) or run with CAP_IPC_LOCK");
    }
    // Prefaulted even when locking was refused: the first cycles then at least find the pages.
    PrefaultStack();
  }

  // 3. The scheduling class.
  if (config_.scheduling) {
    sched_param p{};
    p.sched_priority = config_.priority;
    const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (e == 0) {
      r.scheduled = true;
      r.priority = config_.priority;
    } else {
      r.refused.push_back("SCHED_FIFO at priority " + std::to_string(config_.priority) + ": " + ErrnoText(e));
      grant.push_back("allow real-time priorities (`<user> - rtprio " + std::to_string(config_.priority) +
                      "` in /etc/security/limits.conf, then log in again) or run with CAP_SYS_NICE");
    }
  }

  if (!r.refused.empty()) {
    std::string line = "warning: realtime: running best-effort; refused: ";
    for (std::size_t i = 0; i < r.refused.size(); ++i) line += (i ? "; " : "") + r.refused[i];
    if (!grant.empty()) line += ". To grant: ";
    for (std::size_t i = 0; i < grant.size(); ++i) line += (i ? "; " : "") + grant[i];
    line += ". (realtime: {scheduling: false} skips SCHED_FIFO on purpose.)";
    r.warning = line;
    if (warnings) {
      std::fprintf(warnings, "%s\n", line.c_str());
      std::fflush(warnings);
    }
  }
  return r;
}

}  // namespace s4c::hw
