// The real-time thread's setup (hw/realtime_setup.h): what the machine refuses is recorded and
// named in exactly one warning line with how to grant it, and what it grants is applied. No
// test here runs at real-time priority: SCHED_FIFO is only ever requested in a forked child
// that has first given up the right to get it, and that exits at once.

#include <s4c/hw/realtime_setup.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <linux/capability.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <thread>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// What `apply` wrote to the warning stream, and the report.
std::pair<std::string, RealTimeReport> ApplyCapturing(const RealTimeConfig& config) {
  std::FILE* f = std::tmpfile();
  RealTimeReport r = RealTimeSetup(config).Apply(f);
  std::rewind(f);
  std::string text;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, f)) text.append(buffer, n);
  std::fclose(f);
  return {text, r};
}

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(RealTimeSetup, AnImpossibleCpuIsRefusedInOneWarningLine) {
  if (LastAllowedCpu() >= 63) GTEST_SKIP() << "this machine has a CPU 63";
  RealTimeConfig config;
  config.cpu = 63;
  config.scheduling = false;
  config.lock_memory = false;
  const auto [text, r] = ApplyCapturing(config);
  EXPECT_EQ(r.cpu, -1);
  ASSERT_EQ(r.refused.size(), 1u);
  EXPECT_EQ(r.refused[0], "pinning to CPU 63: Invalid argument");
  EXPECT_TRUE(r.best_effort());
  EXPECT_EQ(Lines(text), 1) << text;
  EXPECT_EQ(text, r.warning + "\n");
  EXPECT_THAT(text, HasSubstr("running best-effort"));
  EXPECT_THAT(text, HasSubstr("set realtime.cpu to one this process may use (0.." + std::to_string(LastAllowedCpu())));
  EXPECT_THAT(text, Not(HasSubstr("rtprio")));  // scheduling: false is a choice, not a refusal
}

TEST(RealTimeSetup, PinsToTheLastAllowedCpuWithoutAWarning) {
  RealTimeConfig config;
  config.scheduling = false;
  config.lock_memory = false;
  std::string text;
  RealTimeReport r;
  int ran_on = -2;
  // On a thread of its own, so the test program keeps its CPU mask.
  std::thread t([&] {
    std::tie(text, r) = ApplyCapturing(config);
    ran_on = sched_getcpu();
  });
  t.join();
  EXPECT_EQ(r.cpu, LastAllowedCpu());
  EXPECT_EQ(ran_on, r.cpu);
  EXPECT_FALSE(r.scheduled);
  EXPECT_TRUE(r.refused.empty());
  EXPECT_EQ(text, "");
}

// Drops CAP_SYS_NICE and CAP_IPC_LOCK from this process (a root test runner has them) and sets
// the rtprio and memlock limits to 0, so SCHED_FIFO and mlockall must be refused.
void GiveUpRealTimeRights() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (syscall(SYS_capget, &header, data) == 0) {
    const unsigned drop = (1u << CAP_SYS_NICE) | (1u << CAP_IPC_LOCK);
    data[0].effective &= ~drop;
    data[0].permitted &= ~drop;
    data[0].inheritable &= ~drop;
    syscall(SYS_capset, &header, data);
  }
  const rlimit zero{0, 0};
  setrlimit(RLIMIT_RTPRIO, &zero);
  setrlimit(RLIMIT_MEMLOCK, &zero);
}

TEST(RealTimeSetup, RefusedSchedulingAndMemoryLockAreNamedWithHowToGrantThem) {
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(pipe_fds[0]);
    GiveUpRealTimeRights();
    RealTimeConfig config;  // the defaults: SCHED_FIFO 80, mlockall, the last CPU
    const RealTimeReport r = RealTimeSetup(config).Apply(nullptr);
    // Never stay at real-time priority, even if it was granted after all.
    sched_param p{};
    sched_setscheduler(0, SCHED_OTHER, &p);
    const std::string out = std::to_string(r.scheduled) + std::to_string(r.memory_locked) + "\n" + r.warning;
    const ssize_t written = write(pipe_fds[1], out.data(), out.size());
    _exit(written == static_cast<ssize_t>(out.size()) ? 0 : 1);
  }
  close(pipe_fds[1]);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) > 0;) out.append(buffer, static_cast<std::size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(out.substr(0, 3), "00\n") << out;  // neither scheduled nor locked
  const std::string warning = out.substr(3);
  EXPECT_EQ(Lines(warning), 0) << "one line, no line break inside: " << warning;
  EXPECT_THAT(warning, HasSubstr("refused: mlockall: "));
  EXPECT_THAT(warning, HasSubstr("SCHED_FIFO at priority 80: Operation not permitted"));
  EXPECT_THAT(warning, HasSubstr("rtprio 80` in /etc/security/limits.conf"));
  EXPECT_THAT(warning, HasSubstr("CAP_SYS_NICE"));
  EXPECT_THAT(warning, HasSubstr("memlock"));
  EXPECT_THAT(warning, Not(HasSubstr("pinning")));  // the last CPU was granted
}

TEST(RealTimeSetup, RefusesABadConfigByField) {
  RealTimeConfig config;
  config.priority = 0;
  EXPECT_THROW(RealTimeSetup{config}, FieldError);
}

}  // namespace
}  // namespace s4c::hw
