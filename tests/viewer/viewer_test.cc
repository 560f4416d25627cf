// `s4c view` as a user runs it: screenshots of live runs under a virtual X server (xvfb-run),
// and the errors of bad input and of a missing display. Label `viewer`; the window tests skip,
// saying why, where xvfb-run is not installed.

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;  // -1: killed by a signal (a crash)
  std::string output;  // stdout and stderr
};

Result Shell(const std::string& command) {
  Result r;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), &pclose);
  if (!pipe) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe.get())) r.output += buffer;
  const int status = pclose(pipe.release());
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

const std::string kS4c = S4C_S4C_BINARY;
const std::string kXvfb = "xvfb-run -a -s \"-screen 0 1280x720x24\" ";

bool HaveXvfbRun() { return Shell("command -v xvfb-run").exit_code == 0; }

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

Png ReadPng(const std::string& path) {
  Png out;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return {};
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  return out;
}

// What a screenshot of a drawn scene has and a blank or failed one has not.
struct Content {
  std::size_t colours = 0;   // distinct RGB values
  double top_share = 1;      // share of the pixels in the most common colour
};

Content Measure(const Png& png) {
  std::map<unsigned, std::size_t> counts;
  for (std::size_t i = 0; i + 2 < png.rgb.size(); i += 3)
    ++counts[(png.rgb[i] << 16) | (png.rgb[i + 1] << 8) | png.rgb[i + 2]];
  Content c;
  c.colours = counts.size();
  std::size_t top = 0;
  for (const auto& [colour, n] : counts) top = std::max(top, n);
  c.top_share = png.rgb.empty() ? 1.0 : static_cast<double>(top) / (png.rgb.size() / 3);
  return c;
}

// Share of the pixels below row `from` (under the overlay's text, whose numbers change too)
// whose colour differs by more than 30 (of 255) in some channel.
double Changed(const Png& a, const Png& b, int from) {
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty() || from >= a.height) return 0;
  std::size_t changed = 0;
  const std::size_t begin = static_cast<std::size_t>(from) * a.width * 3;
  for (std::size_t i = begin; i + 2 < a.rgb.size(); i += 3) {
    bool differs = false;
    for (int k = 0; k < 3; ++k) differs |= std::abs(int(a.rgb[i + k]) - int(b.rgb[i + k])) > 30;
    changed += differs;
  }
  return static_cast<double>(changed) / ((a.rgb.size() - begin) / 3);
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_viewer_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs `s4c view ARGS --screenshot FILE` under xvfb-run; `at` is the simulated time the viewer
// must say it took the screenshot at ("t = 2.000 s").
Png Screenshot(const std::string& args, const fs::path& file, const std::string& at) {
  const Result r = Shell(kXvfb + kS4c + " view " + args + " --screenshot " + file.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(file)) << r.output;
  EXPECT_NE(r.output.find("wrote " + file.string() + " (1280x720, " + at + ")"), std::string::npos) << r.output;
  return ReadPng(file.string());
}

void ExpectDrawnScene(const Png& png, const std::string& what) {
  ASSERT_EQ(png.width, 1280) << what;
  ASSERT_EQ(png.height, 720) << what;
  const Content c = Measure(png);
  std::printf("%s: %zu colours, the most common on %.1f%% of the pixels\n", what.c_str(), c.colours, 100 * c.top_share);
  // A cleared window has one colour, the overlay's anti-aliased text on it some hundred; the
  // shaded arms, floor and sky well over a thousand (1500 to 3400 in the screenshots here).
  EXPECT_GT(c.colours, 1000u) << what;
  EXPECT_LT(c.top_share, 0.5) << what << ": mostly one colour";
}

TEST(Viewer, DoorStudyRunsLiveAndItsScreenshotShowsTheScene) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run not found (Debian: apt-get install xvfb xauth): no X server for the window";
  const fs::path dir = TempDir("door");
  const Png png = Screenshot("scenarios/door.yaml --exit-after 2", dir / "door.png", "t = 2.000 s");
  ExpectDrawnScene(png, "door");
  fs::remove_all(dir);
}

TEST(Viewer, FreeMotionMovesTheArmsBetweenScreenshots) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run not found (Debian: apt-get install xvfb xauth): no X server for the window";
  const fs::path dir = TempDir("free");
  // The same run at two instants: the operator's torque moves the leader and the follower follows,
  // so below the overlay (its top 200 rows) the arms are what changes.
  const Png early = Screenshot("scenarios/free_motion.yaml --controller 4c-DC --camera leader_closeup --exit-after 0.2", dir / "early.png", "t = 0.200 s");
  const Png late = Screenshot("scenarios/free_motion.yaml --controller 4c-DC --camera leader_closeup --exit-after 1.2", dir / "late.png", "t = 1.200 s");
  ExpectDrawnScene(early, "free motion at 0.2 s");
  ExpectDrawnScene(late, "free motion at 1.2 s");
  const double changed = Changed(early, late, 200);
  std::printf("free motion: %.1f%% of the pixels changed between 0.2 s and 1.2 s\n", 100 * changed);
  EXPECT_GT(changed, 0.01) << "the arms did not move between 0.2 s and 1.2 s";
  // A paused viewer holds the run after its first cycle: half a wall second later it is still there.
  const Png paused = Screenshot("scenarios/free_motion.yaml --controller 4c-DC --paused --exit-after 0.5", dir / "paused.png",
                                "t = 0.002 s");
  ExpectDrawnScene(paused, "free motion, paused");
  fs::remove_all(dir);
}

TEST(Viewer, HardContactRunsWithTheFreeCamera) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run not found (Debian: apt-get install xvfb xauth): no X server for the window";
  const fs::path dir = TempDir("contact");
  ExpectDrawnScene(Screenshot("scenarios/hard_contact.yaml --camera free --slow 1/2 --exit-after 0.5", dir / "c.png", "t = 0.500 s"),
                   "hard contact, free camera");
  fs::remove_all(dir);
}

// Bad input fails before a window opens: these run without a display, so a message about the
// display would mean the input was not checked first.
TEST(Viewer, BadInputIsReportedBeforeAWindowOpens) {
  Result r = Shell("env -u DISPLAY " + kS4c + " view scenarios/no_such_scenario.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_scenario.yaml"), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --controller 5c-XX");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--controller: unknown controller '5c-XX' (expected one of"), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/free_motion.yaml --camera ceiling");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--camera: the scene has no camera 'ceiling' (expected one of"), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/free_motion.yaml --magnitude 7");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--magnitude: expected 0.."), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --trial 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is a door study"), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --slow 2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--slow: expected 1/16 <= F <= 1"), std::string::npos) << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --slow 1/32");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--slow: expected 1/16 <= F <= 1 (real time is the fastest), found 1/32"), std::string::npos)
      << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --slow quarter");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--slow: expected a number or a fraction such as 1/4, found 'quarter'"), std::string::npos)
      << r.output;

  r = Shell("env -u DISPLAY " + kS4c + " view scenarios/door.yaml --screenshot x.png");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--screenshot: needs --exit-after"), std::string::npos) << r.output;
}

TEST(Viewer, NoDisplayIsAClearErrorNotACrash) {
  const Result r = Shell("env -u DISPLAY -u WAYLAND_DISPLAY " + kS4c + " view scenarios/free_motion.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot open a window"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("DISPLAY is not set"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
}

// A display whose OpenGL is too old for MuJoCo (Mesa told to claim 1.1; Xvfb's GL is Mesa's):
// MuJoCo's fatal error is reported and the viewer exits, instead of MuJoCo's "Press Enter".
TEST(Viewer, AnOpenGlTooOldForMujocoIsAClearError) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run not found (Debian: apt-get install xvfb xauth): no X server for the window";
  const Result r = Shell("MESA_GL_VERSION_OVERRIDE=1.1 " + kXvfb + kS4c + " view scenarios/free_motion.yaml < /dev/null");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("s4c view: error: MuJoCo: OpenGL version 1.5 or higher required"), std::string::npos) << r.output;
}

// An s4c without s4c-view beside it (a build without GLFW) says what to install.
TEST(Viewer, WithoutTheViewerProgramSaysHowToGetIt) {
  const fs::path dir = TempDir("alone");
  fs::copy_file(kS4c, dir / "s4c");
  const Result r = Shell((dir / "s4c").string() + " view scenarios/door.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("s4c view: the viewer program " + (dir / "s4c-view").string() + " is not installed"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("libglfw3-dev"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Viewer, HelpListsTheControls) {
  const Result r = Shell(kS4c + " view --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"--controller", "--screenshot", "--exit-after", "space", "pause", "contact forces", "restart"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << " missing from:\n" << r.output;
}

}  // namespace
