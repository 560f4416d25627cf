// AtomicFile: an output is complete or absent, and a failed write names the file and the reason.

#include <s4c/controller/common.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/run/log.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace s4c {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("s4c_atomic_file_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, TheTargetAppearsOnlyAtCommit) {
  const fs::path dir = TempDir("commit");
  const fs::path target = dir / "report.md";
  {
    AtomicFile f(target.string());
    f.Write("# title\n");
    f.Printf("%d rows\n", 3);
    EXPECT_FALSE(fs::exists(target)) << "the target must not exist before Commit";
    EXPECT_TRUE(fs::exists(f.temporary()));
    EXPECT_EQ(fs::path(f.temporary()).parent_path(), dir) << "the temporary must be on the target's filesystem";
    f.Commit();
  }
  EXPECT_EQ(Read(target), "# title\n3 rows\n");
  EXPECT_EQ(Entries(dir), 1) << "no temporary left";
  fs::remove_all(dir);
}

TEST(AtomicFile, WithoutCommitTheOldFileStaysAndNoTemporaryIsLeft) {
  const fs::path dir = TempDir("abandon");
  const fs::path target = dir / "metrics.json";
  WriteFileAtomically(target.string(), "old\n");
  {
    AtomicFile f(target.string());
    f.Write("new, but the run failed before it was complete");
  }
  EXPECT_EQ(Read(target), "old\n");
  EXPECT_EQ(Entries(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, AFullDeviceNamesTheFileAndTheReason) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full on this machine";
  // /dev/full takes the open and fails every write with ENOSPC. Buffered, the failure may
  // surface at the write or only at Commit's flush; either must throw.
  const std::string big(1 << 20, 'x');
  try {
    AtomicFile f("/dev/full");
    f.Write(big);
    f.Commit();
    ADD_FAILURE() << "writing 1 MB to /dev/full succeeded";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/full: write failed: No space left on device"));
  }
  try {
    AtomicFile f("/dev/full");
    f.Write("a few bytes that fit the buffer");
    f.Commit();
    ADD_FAILURE() << "a small write to /dev/full committed";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/full: write failed: No space left on device"));
  }
  EXPECT_TRUE(fs::exists("/dev/full")) << "the device must not have been replaced";
}

TEST(AtomicFile, TheLogWritersThrowOnAFullDevice) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full on this machine";
  Log log;
  const int x = log.AddScalar("x", "1", "a value");
  log.Reserve(10);
  for (int i = 0; i < 10; ++i) {
    log.NewRow();
    log.Set(x, i);
  }
  for (auto* write : {&WriteCsv, &WriteJson}) {
    try {
      write(log, "/dev/full");
      ADD_FAILURE() << "a log was written to /dev/full";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("/dev/full: write failed: No space left on device"));
    }
  }
}

TEST(AtomicFile, AMissingFolderOrADirectoryIsRefusedByName) {
  try {
    AtomicFile f("/nonexistent-s4c-dir/report.md");
    ADD_FAILURE() << "created a file in a missing folder";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-s4c-dir/report.md: cannot create"));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
  const fs::path dir = TempDir("directory");
  try {
    WriteFileAtomically(dir.string(), "x");
    ADD_FAILURE() << "wrote over a directory";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.string() + ": cannot write the file: it is a directory"));
  }
  fs::remove_all(dir);
}

TEST(AtomicFile, CommitTwiceAndWriteAfterCommitAreErrors) {
  const fs::path dir = TempDir("twice");
  AtomicFile f((dir / "a.txt").string());
  f.Write("a");
  f.Commit();
  EXPECT_THROW(f.Commit(), Error);
  EXPECT_THROW(f.Write("b"), Error);
  EXPECT_EQ(Read(dir / "a.txt"), "a");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c
