// The progress reporter of the long runs: one updating line on a terminal, one line per update
// in a log; and the commands' progress as a log sees it.

#include <s4c/scenarios/progress.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Written(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Progress, OneLinePerUpdateInALog) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("evaluate", f, false);
    p.Update(1, 4, "free_motion/2c-GC_m0_t0");
    p.Update(2, 4, "free_motion/2c-GC_m0_t1");
    p.Note("note: something");
    p.Update(4, 4, "hard_contact/4c-DC_m1_t2");
  }
  const std::string text = Written(f);
  std::fclose(f);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  const auto lines = Lines(text);
  ASSERT_EQ(lines.size(), 4u) << text;
  EXPECT_THAT(lines[0], HasSubstr("evaluate  25 % 1/4 free_motion/2c-GC_m0_t0"));
  EXPECT_THAT(lines[0], HasSubstr("ETA"));
  EXPECT_EQ(lines[2], "note: something");
  EXPECT_THAT(lines[3], HasSubstr("100 % 4/4"));
  EXPECT_THAT(lines[3], HasSubstr("done"));
}

TEST(Progress, OneUpdatingLineOnATerminal) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("door", f, true);
    p.Update(0, 2, "2c-GC-LFB");
    p.Update(1, 2, "4c-DC");
    p.Update(2, 2, "");
  }
  const std::string text = Written(f);
  std::fclose(f);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 3);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);  // Finish ends the line
  // The shorter last line is padded over the longer one before it.
  std::vector<std::string> shown;
  std::istringstream in(text);
  for (std::string s; std::getline(in, s, '\r');) shown.push_back(s);
  ASSERT_EQ(shown.size(), 4u);  // "", then one per update
  EXPECT_GE(shown[3].size() - 1, shown[2].size());
}

TEST(Progress, DurationsReadAsTime) {
  EXPECT_EQ(Progress::Duration(4.4), "4 s");
  EXPECT_EQ(Progress::Duration(125), "2 min 05 s");
  EXPECT_EQ(Progress::Duration(3720), "1 h 02 min");
  EXPECT_EQ(Progress::Duration(NAN), "?");
}

TEST(Progress, ACommandsProgressInALogFileIsOneLinePerStep) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_progress_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = std::string(S4C_S4C_BINARY) + " sweep --values 0.2,0.4,0.6 --out " + dir.string() + " > " +
                          (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(dir / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  const auto lines = Lines(text);
  ASSERT_EQ(lines.size(), 3u) << text;
  for (size_t i = 0; i < lines.size(); ++i) {
    EXPECT_THAT(lines[i], HasSubstr("sweep cf")) << text;
    EXPECT_THAT(lines[i], HasSubstr(std::to_string(i + 1) + "/3")) << text;
    EXPECT_THAT(lines[i], HasSubstr(i + 1 < lines.size() ? "ETA" : "done")) << text;
  }
  fs::remove_all(dir);
}

// A door run (24 s simulated, about 90 s with renders) reports from inside the run, every 4 s
// of simulated time, not only between controllers.
TEST(Progress, ADoorRunReportsFromInsideTheRun) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_progress_door_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = std::string(S4C_S4C_BINARY) + " door --controllers 4c-DC --no-render --out " + dir.string() +
                          " > " + (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(dir / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  int inside = 0;
  for (const auto& line : Lines(text)) {
    EXPECT_THAT(line, HasSubstr("door")) << text;
    inside += line.find("4c-DC, t = ") != std::string::npos;
  }
  EXPECT_GE(inside, 5) << text;  // t = 4, 8, ..., 24 s
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c::scenarios
