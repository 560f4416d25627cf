// The door run's renders on a worker thread write the same bytes as rendering on the
// simulation's thread, and the key frames' cameras are chosen per event.

#include <s4c/scenarios/door_study.h>
#include <s4c/sim/video_writer.h>
#include "tests/support/error_message.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The first 9 s of the plan (approach, grasp, the handle turned: the latch releases near 8 s)
// at a small size and frame rate, rendered once on a worker thread and once inline.
TEST(DoorRender, WorkerThreadWritesTheSameBytesAsTheSimulationsThread) {
  DoorStudyConfig config = LoadDoorStudy(testing::ScenarioFile("door.yaml"));
  config.duration = 9.0;
  config.render.width = 320;
  config.render.height = 240;
  config.render.fps = 5;
  const fs::path base = fs::temp_directory_path() / ("s4c_door_render_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const DoorLog threaded = RunDoorTrial(config, "4c-DC", {(base / "threaded").string(), true, true});
  const DoorLog inline_ = RunDoorTrial(config, "4c-DC", {(base / "inline").string(), true, false});
  ASSERT_EQ(threaded.key_frames.size(), inline_.key_frames.size());
  // approach and handle, from their cameras, and the end.
  EXPECT_GE(threaded.key_frames.size(), 3u);
  for (size_t i = 0; i < threaded.key_frames.size(); ++i) {
    EXPECT_EQ(threaded.key_frames[i].first, inline_.key_frames[i].first);
    const std::string a = Bytes(threaded.key_frames[i].second);
    EXPECT_GT(a.size(), 1000u) << threaded.key_frames[i].second;
    EXPECT_EQ(a, Bytes(inline_.key_frames[i].second)) << threaded.key_frames[i].second << " differs from "
                                                      << inline_.key_frames[i].second;
  }
  EXPECT_EQ(threaded.render_stats.stills, static_cast<int>(threaded.key_frames.size()));
  if (sim::VideoWriter::Available()) {
    EXPECT_EQ(threaded.render_stats.video_frames, 45);  // 9 s at 5 fps
    ASSERT_FALSE(threaded.video.empty());
    const std::string a = Bytes(threaded.video);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, Bytes(inline_.video)) << "the MP4s differ";
  }
  fs::remove_all(base);
}

TEST(DoorRender, KeyFrameCamerasArePerEventAndChecked) {
  DoorStudyConfig config = LoadDoorStudy(testing::ScenarioFile("door.yaml"));
  DoorRenderConfig r;
  r.camera = "door";
  r.also = {"door_top"};
  r.key_frames.contact = {"door_contact", "door"};
  EXPECT_EQ(r.CamerasOf("approach"), (std::vector<std::string>{"door", "door_top"}));
  EXPECT_EQ(r.CamerasOf("contact"), (std::vector<std::string>{"door_contact", "door"}));
  // An event that does not exist, a camera the scene lacks, a camera twice: file, line, key.
  const std::string event = testing::MutatedScenario("door.yaml", "key_frames:", "key_frames:\n    opened: [door]");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(event); }),
              ::testing::AllOf(HasSubstr(event + ":"), HasSubstr("opened"), HasSubstr("approach")));
  const std::string camera = testing::MutatedScenario("door.yaml", "end: [door, door_far_side]", "end: [door, kitchen]");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(camera); }),
              ::testing::AllOf(HasSubstr(camera + ":"), HasSubstr("render.key_frames.end"), HasSubstr("kitchen"),
                               HasSubstr("door_top")));
  const std::string twice = testing::MutatedScenario("door.yaml", "end: [door, door_far_side]", "end: [door, door]");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(twice); }),
              ::testing::AllOf(HasSubstr("render.key_frames.end"), HasSubstr("listed twice")));
  (void)config;
}

}  // namespace
}  // namespace s4c::scenarios
