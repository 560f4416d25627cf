// Output on a full disk: the s4c program run as a user would, its --out on a small tmpfs
// (mounted in a private mount namespace: unshare --user --map-root-user as an ordinary user,
// unshare --mount as root, as CI runs). Whatever file the disk fills at, the run must exit
// non-zero naming that file, print no "wrote" for it, leave no temporary and no empty or
// truncated file under an output's name, and leave no report.md (written last) that would make
// the folder look complete.

#include "tests/support/run_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>

namespace s4c {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The shell wrapper for `script` run with the tmpfs mounted at $D (and s4c at $S), or "" when
// this machine can make no private mount namespace.
std::string Wrapper() {
  static const std::string wrapper = [] {
    for (const std::string w : {"unshare --user --map-root-user --mount", "unshare --mount"}) {
      const auto r = testing::RunCommand(w + " sh -c 'd=$(mktemp -d) && mount -t tmpfs -o size=2m tmpfs $d && umount $d "
                                             "&& rmdir $d && echo ok'");
      if (r.code == 0 && r.out.find("ok") != std::string::npos) return w;
    }
    return std::string();
  }();
  return wrapper;
}

struct Outcome {
  int code = -1;                        // the s4c run's exit status
  std::string out;                      // its stdout and stderr
  std::map<std::string, long> files;    // every file left in the tmpfs: path relative to it -> bytes
};

// Mounts a 2 MB tmpfs, leaves `free_kb` of it free (a filler file takes the rest), runs
// `s4c <args> --out <tmpfs>/out` and lists what is left.
Outcome RunOnSmallDisk(const std::string& args, int free_kb) {
  const fs::path mount = fs::temp_directory_path() / ("s4c_full_disk_" + std::to_string(getpid()));
  fs::create_directories(mount);
  std::ostringstream script;
  script << "D=" << mount.string() << "; mount -t tmpfs -o size=2m tmpfs $D || exit 97; "
         << "dd if=/dev/zero of=$D/filler bs=1k count=" << (2048 - free_kb) << " 2>/dev/null; "
         << "echo \">>> run\"; " << S4C_S4C_BINARY << " " << args << " --out $D/out 2>&1; echo \">>> exit $?\"; "
         << "cd $D && find . -type f ! -name filler -printf \">>> file %s %P\\n\"; cd /; umount $D";
  const testing::CommandResult r = testing::RunCommand(Wrapper() + " sh -c '" + script.str() + "'");
  fs::remove(mount);
  Outcome o;
  std::istringstream lines(r.out);
  std::string line;
  bool in_run = false;
  while (std::getline(lines, line)) {
    if (line == ">>> run") {
      in_run = true;
    } else if (line.rfind(">>> exit ", 0) == 0) {
      o.code = std::stoi(line.substr(9));
      in_run = false;
    } else if (line.rfind(">>> file ", 0) == 0) {
      const std::string rest = line.substr(9);
      const size_t space = rest.find(' ');
      o.files[rest.substr(space + 1)] = std::stol(rest.substr(0, space));
    } else if (in_run) {
      o.out += line + "\n";
    }
  }
  EXPECT_NE(r.code, 97) << "could not mount the tmpfs: " << r.out;
  return o;
}

// The first file named after "s4c: error: ", relative to the tmpfs, or "": "s4c: error: <path>:
// ...", or a command of many jobs listing each failed job as "  <job>: <path>: ...".
std::string FailedFile(const std::string& out) {
  const std::string tag = "s4c: error: ";
  const size_t at = out.find(tag);
  if (at == std::string::npos) return "";
  const std::string rest = out.substr(at + tag.size());
  const size_t out_dir = rest.find("/out/");
  if (out_dir == std::string::npos) return "";
  const size_t colon = rest.find(':', out_dir);
  if (colon == std::string::npos || rest.find('\n', out_dir) < colon) return "";
  return rest.substr(out_dir + 1, colon - out_dir - 1);
}

// What every run into a too-small disk must show, whichever file filled it.
void ExpectNothingLost(const Outcome& o, const std::string& what) {
  for (const auto& [path, bytes] : o.files) {
    EXPECT_EQ(path.find(".tmp."), std::string::npos) << what << ": a temporary was left: " << path;
    EXPECT_GT(bytes, 0) << what << ": an empty file under an output's name: " << path;
  }
  if (o.code == 0) {
    EXPECT_TRUE(o.files.count("out/report.md")) << what << ": exit 0 without a report:\n" << o.out;
    return;
  }
  const std::string failed = FailedFile(o.out);
  ASSERT_FALSE(failed.empty()) << what << ": the error names no file under --out:\n" << o.out;
  EXPECT_THAT(o.out, HasSubstr("No space left on device")) << what;
  EXPECT_FALSE(o.files.count(failed)) << what << ": the file that failed is left behind: " << failed;
  const std::string name = fs::path(failed).filename().string();
  std::istringstream lines(o.out);
  std::string line;
  while (std::getline(lines, line))
    if (line.find("wrote") != std::string::npos) {
      EXPECT_EQ(line.find(name), std::string::npos) << what << ": says it wrote the file that failed: " << line;
    }
  EXPECT_FALSE(o.files.count("out/report.md")) << what << ": a report after a failed write makes the folder look complete";
}

TEST(FullDisk, EvaluateFailsNamingTheFileAndLosesNothingSilently) {
  if (Wrapper().empty()) GTEST_SKIP() << "no private mount namespace (neither unprivileged user namespaces nor root)";
  // Two 1 s free-motion trials (one per magnitude) write an end frame of ~0.1 MB and ~0.2 MB
  // of CSV each, then metrics.json, the plots and report.md: the free space below fails at the
  // end frame, then at a CSV, and (the last) leaves room for all of it.
  int failures = 0;
  for (const int free_kb : {16, 256, 1900}) {
    const Outcome o = RunOnSmallDisk("evaluate scenarios/free_motion.yaml --trials 1 --duration 1 --controllers 4c-DC", free_kb);
    ExpectNothingLost(o, "evaluate with " + std::to_string(free_kb) + " kB free");
    failures += o.code != 0;
    if (free_kb == 16) {
      EXPECT_NE(o.code, 0) << "16 kB cannot hold a trial's end frame or CSV:\n" << o.out;
      EXPECT_THAT(o.out, ::testing::Not(HasSubstr("wrote"))) << o.out;
    }
    if (free_kb == 1900) {
      EXPECT_EQ(o.code, 0) << "1.9 MB holds a 1 s evaluation:\n" << o.out;
    }
  }
  EXPECT_GE(failures, 1);
}

TEST(FullDisk, RunFailsNamingTheFile) {
  if (Wrapper().empty()) GTEST_SKIP() << "no private mount namespace (neither unprivileged user namespaces nor root)";
  for (const int free_kb : {8, 64}) {
    const Outcome o = RunOnSmallDisk("run --duration 0.5 --width 160 --height 120", free_kb);
    ExpectNothingLost(o, "run with " + std::to_string(free_kb) + " kB free");
    EXPECT_NE(o.code, 0) << o.out;
    EXPECT_THAT(o.out, ::testing::Not(HasSubstr("wrote"))) << o.out;
  }
}

}  // namespace
}  // namespace s4c
