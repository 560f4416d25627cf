#include <s4c/sim/video_writer.h>

#include <s4c/controller/common.h>

#include <algorithm>
#include <cerrno>
#include <iterator>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <unistd.h>

namespace s4c::sim {

bool VideoWriter::Available() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, const std::string& preset)
    : path_(path), temporary_(path + ".tmp." + std::to_string(::getpid())), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw Error(path + ": video size " + std::to_string(width) + "x" + std::to_string(height) +
                ": H.264 needs positive even sizes");
  if (!(fps > 0)) throw Error(path + ": video frame rate must be > 0");
  static const char* const kPresets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                         "medium",    "slow",      "slower",   "veryslow"};
  if (std::find(std::begin(kPresets), std::end(kPresets), preset) == std::end(kPresets))
    throw Error(path + ": unknown x264 preset '" + preset + "' (ultrafast, superfast, veryfast, faster, fast, medium, slow, slower, veryslow)");
  // A closed pipe must surface as an error from fwrite, not kill the process.
  std::signal(SIGPIPE, SIG_IGN);
  const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " + std::to_string(width) + "x" +
                          std::to_string(height) + " -r " + std::to_string(fps) +
                          " -i - -an -c:v libx264 -preset " + preset + " -pix_fmt yuv420p -crf 23 -movflags +faststart -f mp4 '" + temporary_ + "'";
  pipe_ = popen(cmd.c_str(), "w");
  if (!pipe_) throw Error(path + ": cannot start ffmpeg");
}

VideoWriter::~VideoWriter() {
  if (pipe_) pclose(pipe_);
  if (!done_) std::remove(temporary_.c_str());
}

void VideoWriter::Write(const Image& frame) {
  if (!pipe_) throw Error(path_ + ": video already closed");
  if (frame.width != width_ || frame.height != height_ || frame.rgb.size() != size_t(3) * width_ * height_)
    throw Error(path_ + ": frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                ", expected " + std::to_string(width_) + "x" + std::to_string(height_));
  if (std::fwrite(frame.rgb.data(), 1, frame.rgb.size(), pipe_) != frame.rgb.size())
    throw Error(path_ + ": ffmpeg stopped taking frames");
  ++frames_;
}

void VideoWriter::Close() {
  if (!pipe_) return;
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  done_ = true;
  if (status != 0) {
    std::remove(temporary_.c_str());
    throw Error(path_ + ": ffmpeg failed (exit status " + std::to_string(status) + "; the video was not written)");
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary_.c_str());
    throw Error(path_ + ": rename of " + temporary_ + " failed: " + std::strerror(error) + " (the video was not written)");
  }
}

}  // namespace s4c::sim
