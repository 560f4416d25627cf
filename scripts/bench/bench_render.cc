// Where a door video frame's time goes: mjv_updateScene, mjr_render (with or without MuJoCo's
// shadow, reflection and skybox passes), mjr_readPixels, and ffmpeg's encoding per x264 preset.
// The scene is the door study's, its joints swung about the start pose, 640 x 480 from the
// `door` camera.
//
//   build/bin/bench_render [frames]        (LP_NUM_THREADS=n sets llvmpipe's rasteriser threads)

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>
#include <s4c/sim/world.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace s4c;
using namespace s4c::scenarios;

namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 100;
  const DoorStudyConfig config = LoadDoorStudy(ModelPath("scenarios/door.yaml"));
  sim::World world(DoorScene(config, 1));
  // Frame k: every joint swung about its start, so that the encoder sees motion as in a run.
  mjData* d = world.data();
  const std::vector<mjtNum> start(d->qpos, d->qpos + world.model()->nq);
  const auto pose = [&](int k) {
    for (int j = 0; j < world.model()->nq; ++j) d->qpos[j] = start[j] + 0.2 * std::sin(0.12 * k + j);
    mj_forward(world.model(), d);
  };
  pose(0);
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("640 x 480, camera 'door', %d frames, LP_NUM_THREADS=%s\n", frames, threads ? threads : "(unset)");
  std::printf("%-34s %9s %9s %9s %9s\n", "passes", "scene ms", "draw ms", "read ms", "total ms");
  struct Case {
    const char* name;
    sim::RenderPasses passes;
  };
  const std::vector<Case> cases{{"shadows, reflections, skybox", {true, true, true}},
                                {"no shadows", {false, true, true}},
                                {"no reflections", {true, false, true}},
                                {"no skybox", {true, true, false}},
                                {"none of the three", {false, false, false}},
                                {"no shadows, no reflections", {false, false, true}},
                                {"shadow map 1024, no reflections", {true, false, true, 1024}},
                                {"shadow map 512, no reflections", {true, false, true, 512}}};
  std::vector<sim::Image> images;
  for (const Case& c : cases) {
    sim::OffscreenRenderer renderer(world.model(), 640, 480, c.passes);
    renderer.Render(world.data(), "door");  // first frame: textures and shaders uploaded
    const sim::RenderTimes before = renderer.times();
    for (int k = 0; k < frames; ++k) {
      pose(k);
      sim::Image image = renderer.Render(world.data(), "door", {"time\nphase", "1.00 s\ngrasp"});
      if (images.size() < static_cast<size_t>(frames) && c.passes.shadows && c.passes.reflections) images.push_back(std::move(image));
    }
    // The last frame of each case, to see what a pass adds.
    const std::string png = (std::filesystem::temp_directory_path() /
                             ("s4c_bench_render_" + std::to_string(&c - cases.data()) + ".png")).string();
    sim::WritePng(png, renderer.Render(world.data(), "door"));
    const sim::RenderTimes& t = renderer.times();
    const double n = t.frames - before.frames;
    const double scene = (t.scene - before.scene) / n * 1e3, draw = (t.draw - before.draw) / n * 1e3,
                 read = (t.read - before.read) / n * 1e3;
    std::printf("%-34s %9.2f %9.2f %9.2f %9.2f\n", c.name, scene, draw, read, scene + draw + read);
  }
  std::printf("last frame of each case (rows above, from 0): %s\n",
              (std::filesystem::temp_directory_path() / "s4c_bench_render_<row>.png").string().c_str());
  if (!sim::VideoWriter::Available()) {
    std::printf("ffmpeg not found: no encoding figures\n");
    return 0;
  }
  std::printf("\n%-12s %14s %14s %10s\n", "x264 preset", "write ms/frame", "close ms", "MP4 kB");
  const std::string path = (std::filesystem::temp_directory_path() / "s4c_bench_render.mp4").string();
  for (const char* preset : {"medium", "fast", "veryfast", "ultrafast"}) {
    sim::VideoWriter video(path, 640, 480, 25, preset);
    const double t0 = Now();
    for (const auto& image : images) video.Write(image);
    const double t1 = Now();
    video.Close();
    const double t2 = Now();
    std::printf("%-12s %14.2f %14.1f %10.1f\n", preset, (t1 - t0) / images.size() * 1e3, (t2 - t1) * 1e3,
                std::filesystem::file_size(path) / 1e3);
  }
  std::filesystem::remove(path);
  return 0;
}
