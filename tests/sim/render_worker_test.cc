// The render worker: what it renders matches the renderer on the live state, it reads its own
// copy of the model, loses no frame behind a full queue, and reports the file it failed on.

#include <s4c/scenarios/config.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/render_worker.h>
#include <s4c/sim/world.h>
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace s4c::sim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

SceneConfig Scene() { return scenarios::LoadScene(std::string(S4C_MODELS_DIR) + "/scenes/teleop.yaml"); }

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

fs::path Folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_render_worker_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

RenderWorkerOptions Options(int width, int height, int queue, bool threaded) {
  RenderWorkerOptions o;
  o.width = width;
  o.height = height;
  o.queue = queue;
  o.threaded = threaded;
  return o;
}

void Move(World& world, int steps) {
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < world.arm_count(); ++i) world.arm(i).Hold();
    world.Step();
  }
}

// The worker rebuilds the kinematics from the copied qpos; the direct renderer draws the live
// data's own (after mj_forward, so they describe the same qpos). Same pixels, same PNG bytes.
TEST(RenderWorker, RendersWhatTheRendererDrawsFromTheLiveState) {
  World world(Scene());
  const fs::path dir = Folder("same");
  const TextOverlay overlay{"time\nphase", "1.00 s\ngrasp"};
  RenderWorker worker(world.model(), Options(320, 240, 4, true));
  OffscreenRenderer direct(world.model(), 320, 240);
  for (int k = 0; k < 3; ++k) {
    Move(world, 50);
    mj_forward(world.model(), world.data());
    worker.SubmitStill(world.data(), "overview", overlay, (dir / ("worker" + std::to_string(k) + ".png")).string());
    WritePng((dir / ("direct" + std::to_string(k) + ".png")).string(), direct.Render(world.data(), "overview", overlay));
  }
  worker.Finish();
  EXPECT_EQ(worker.stats().stills, 3);
  for (int k = 0; k < 3; ++k) {
    const std::string a = Bytes((dir / ("worker" + std::to_string(k) + ".png")).string());
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, Bytes((dir / ("direct" + std::to_string(k) + ".png")).string())) << "frame " << k;
  }
  // The overlay is drawn: the same state without it differs.
  WritePng((dir / "plain.png").string(), direct.Render(world.data(), "overview"));
  EXPECT_NE(Bytes((dir / "plain.png").string()), Bytes((dir / "direct2.png").string()));
  fs::remove_all(dir);
}

// The simulation changes its model while it runs (the door's latch, the payload's mass); the
// worker must not read it. Here the original's floor is recoloured after the worker copied it.
TEST(RenderWorker, RendersItsOwnCopyOfTheModel) {
  World world(Scene());
  mj_forward(world.model(), world.data());
  const fs::path dir = Folder("copy");
  RenderWorker worker(world.model(), Options(320, 240, 4, true));
  OffscreenRenderer before(world.model(), 320, 240);
  WritePng((dir / "before.png").string(), before.Render(world.data(), "overview"));
  const int floor = mj_name2id(world.model(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  mjModel* live = world.mutable_model();
  for (int c = 0; c < 3; ++c) live->geom_rgba[4 * floor + c] = 1.0f - live->geom_rgba[4 * floor + c];
  live->geom_matid[floor] = -1;
  worker.SubmitStill(world.data(), "overview", {}, (dir / "worker.png").string());
  worker.Finish();
  EXPECT_EQ(Bytes((dir / "worker.png").string()), Bytes((dir / "before.png").string()));
  OffscreenRenderer after(world.model(), 320, 240);  // the live model does look different now
  WritePng((dir / "after.png").string(), after.Render(world.data(), "overview"));
  EXPECT_NE(Bytes((dir / "after.png").string()), Bytes((dir / "before.png").string()));
  fs::remove_all(dir);
}

// A queue of one frame: the simulation waits for the worker rather than dropping frames, and
// threaded and inline workers write the same bytes.
TEST(RenderWorker, AFullQueueWaitsAndLosesNothing) {
  const fs::path dir = Folder("queue");
  for (bool threaded : {true, false}) {
    World world(Scene());
    RenderWorker worker(world.model(), Options(160, 120, 1, threaded));
    for (int k = 0; k < 12; ++k) {
      Move(world, 20);
      worker.SubmitStill(world.data(), "overview", {"frame", std::to_string(k)},
                         (dir / ((threaded ? "t" : "s") + std::to_string(k) + ".png")).string());
    }
    worker.Finish();
    EXPECT_EQ(worker.stats().stills, 12);
    if (!threaded) {
      EXPECT_EQ(worker.stats().waits, 0);
    }
  }
  for (int k = 0; k < 12; ++k) {
    const std::string a = Bytes((dir / ("t" + std::to_string(k) + ".png")).string());
    EXPECT_GT(a.size(), 100u) << k;
    EXPECT_EQ(a, Bytes((dir / ("s" + std::to_string(k) + ".png")).string())) << "frame " << k;
  }
  fs::remove_all(dir);
}

TEST(RenderWorker, ErrorsComeBackNamingTheFile) {
  World world(Scene());
  {
    RenderWorker worker(world.model(), Options(160, 120, 4, true));
    EXPECT_THAT(testing::ErrorMessage<Error>([&] { worker.SubmitStill(world.data(), "kitchen", {}, "/tmp/x.png"); }),
                ::testing::AllOf(HasSubstr("kitchen"), HasSubstr("overview")));
    const std::string missing = "/nonexistent_s4c_folder/approach.png";
    worker.SubmitStill(world.data(), "overview", {}, missing);
    EXPECT_THAT(testing::ErrorMessage<Error>([&] { worker.Finish(); }), HasSubstr(missing));
  }
  {
    // The worker's error surfaces at a later Submit too, and the frames after it are not written.
    RenderWorker worker(world.model(), Options(160, 120, 1, true));
    const fs::path dir = Folder("error");
    worker.SubmitStill(world.data(), "overview", {}, "/nonexistent_s4c_folder/first.png");
    std::string message;
    for (int k = 0; k < 50 && message.empty(); ++k) {
      try {
        worker.SubmitStill(world.data(), "overview", {}, (dir / ("later" + std::to_string(k) + ".png")).string());
      } catch (const Error& e) {
        message = e.what();
      }
    }
    EXPECT_THAT(message, HasSubstr("/nonexistent_s4c_folder/first.png"));
    EXPECT_THROW(worker.Finish(), Error);
    fs::remove_all(dir);
  }
  if (!VideoWriter::Available()) GTEST_SKIP() << "ffmpeg not installed";
  {
    // ffmpeg gone after the check (PATH without it): the video's path comes back.
    const std::string path = (Folder("noffmpeg") / "run.mp4").string();
    const char* old = std::getenv("PATH");
    const std::string saved = old ? old : "";
    setenv("PATH", "/nonexistent_s4c_bin", 1);
    RenderWorker worker(world.model(), Options(160, 120, 4, true));
    worker.OpenVideo(path, 25);
    setenv("PATH", saved.c_str(), 1);
    const std::string message = testing::ErrorMessage<Error>([&] {
      for (int k = 0; k < 40; ++k) worker.SubmitFrame(world.data(), "overview", {});
      worker.Finish();
    });
    EXPECT_THAT(message, HasSubstr(path));
    EXPECT_FALSE(fs::exists(path));
  }
}

}  // namespace
}  // namespace s4c::sim
