#pragma once
// H.264 MP4 from rendered frames, piped into ffmpeg, which writes `<path>.tmp.<pid>`; Close
// renames it over `path` only once ffmpeg has exited cleanly, so a full disk or a killed run
// leaves no truncated video under the final name. ffmpeg is optional:
// Available() says whether it is on the PATH, and callers fall back to PNG key frames.

#include <s4c/sim/offscreen_renderer.h>

#include <cstdio>
#include <string>

namespace s4c::sim {

class VideoWriter {
 public:
  /// Whether an `ffmpeg` executable is on the PATH.
  static bool Available();
  /// x264's preset of the door videos: see docs/benchmarks.md (Rendering) for what each costs.
  static constexpr const char* kDefaultPreset = "veryfast";
  /// Starts ffmpeg writing `path` (H.264, yuv420p, `fps` frames per second, x264 `preset`) from
  /// width x height RGB frames. Throws s4c::Error if ffmpeg cannot be started, the size is odd
  /// (H.264's 4:2:0 needs even sizes) or the preset is not one of x264's.
  VideoWriter(const std::string& path, int width, int height, double fps, const std::string& preset = kDefaultPreset);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  /// Appends one frame; throws s4c::Error on a size mismatch or a broken pipe.
  void Write(const Image& frame);
  /// Finishes the file and renames it into place; throws s4c::Error naming the path if ffmpeg
  /// failed (e.g. the disk is full; the temporary is then removed). Idempotent. Without it, the
  /// destructor removes the temporary.
  void Close();
  int frames() const noexcept { return frames_; }

 private:
  std::string path_, temporary_;
  int width_, height_;
  FILE* pipe_ = nullptr;
  int frames_ = 0;
  bool done_ = false;
};

}  // namespace s4c::sim
