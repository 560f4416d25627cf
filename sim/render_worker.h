#pragma once
// Renders off the simulation's thread. The simulation copies the state a frame needs (qpos,
// qvel, act, mocap poses, time) and what to do with it (camera, overlay text, the PNG file or
// the video) into a bounded queue; a worker thread with its own copy of the model and its own
// mjData recomputes the kinematics, renders, and writes the PNG or feeds ffmpeg. The model is
// copied when the worker is made because the simulation keeps changing its own (the door's latch
// limit, the hand's payload mass): rendering reads only geometry, which those never touch.
//
// Frames are rendered and written in the order they were submitted, one at a time, so a
// threaded worker writes the same bytes as a synchronous one (`threaded = false`: every job runs
// inside Submit on the caller's thread through the same code). When the queue is full, Submit
// waits for a free slot (counted in stats().waits); nothing is dropped. The first error of the
// worker (a PNG that cannot be written, ffmpeg gone) is kept, later jobs are skipped, and the
// next Submit, Rethrow or Finish throws it, naming the file.

#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <mujoco/mujoco.h>

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace s4c::sim {

/// How a RenderWorker renders.
struct RenderWorkerOptions {
  int width = 640, height = 480;  ///< [px]
  int queue = 16;                 ///< frames that may wait for the worker (>= 1)
  bool threaded = true;           ///< false: render inside Submit, on the caller's thread
  RenderPasses passes;            ///< MuJoCo's shadow, reflection and skybox passes of the stills
  RenderPasses video_passes;      ///< those of the video's frames (shadow_size: `passes`')
};

/// What a RenderWorker did, for reports and measurements.
struct RenderWorkerStats {
  RenderTimes renderer;     ///< the renderer's stages (scene, draw, read) [s]
  double kinematics = 0;    ///< recomputing the kinematics from the copied state [s]
  double png = 0;           ///< compressing and writing PNGs [s]
  double video = 0;         ///< handing frames to ffmpeg (waits while ffmpeg is behind) [s]
  int stills = 0, video_frames = 0;
  int waits = 0;            ///< Submits that found the queue full and waited
  double waited = 0;        ///< the caller's time spent waiting for a free slot [s]
};

/// Renders states of one model in submission order, on a worker thread of its own (or inline).
/// Not real-time safe: Submit copies the state and may wait. One instance per run; it holds its
/// own model copy, mjData, OpenGL context and ffmpeg process, so several may run at once.
class RenderWorker {
 public:
  /// Copies `model` (mj_copyModel; the original may change afterwards) and starts the worker,
  /// which creates its OpenGL context. Throws s4c::Error if the renderer cannot be created (the
  /// offscreen buffer is smaller than the size, libEGL is loaded, OSMesa fails) or `queue` < 1.
  RenderWorker(const mjModel* model, const RenderWorkerOptions& options);
  /// Stops the worker, dropping frames still queued (a run abandoned by an exception); Finish
  /// is what writes them all.
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  /// Starts the video: later SubmitFrame calls append to `path` (H.264 MP4 via ffmpeg, `fps`).
  /// Throws s4c::Error as VideoWriter does. Call before the first SubmitFrame.
  void OpenVideo(const std::string& path, double fps);

  /// Queues a PNG of state `data` (of the model given at construction) from `camera` to `file`.
  /// Throws s4c::Error at once on an unknown camera, or the worker's first error so far.
  void SubmitStill(const mjData* data, const std::string& camera, const TextOverlay& overlay,
                   const std::string& file);
  /// Queues a video frame of `data` from `camera`. Throws as SubmitStill, or if no video is open.
  void SubmitFrame(const mjData* data, const std::string& camera, const TextOverlay& overlay);

  /// Throws the worker's first error so far, if any; does not wait.
  void Rethrow();
  /// Waits for every queued frame, closes the video (renaming it into place) and stops the
  /// worker; throws the first error. Idempotent.
  void Finish();

  /// What the worker did so far (complete after Finish).
  RenderWorkerStats stats();

 private:
  struct Job {
    std::vector<mjtNum> qpos, qvel, act, mocap_pos, mocap_quat;
    mjtNum time = 0;
    std::string camera, file;  // file empty: a video frame
    TextOverlay overlay;
  };

  void Submit(const mjData* data, const std::string& camera, const TextOverlay& overlay, const std::string& file);
  void Run();                // the worker thread's loop
  void Execute(Job& job);    // render one job; throws what the renderer or writers throw
  void Stop();

  RenderWorkerOptions options_;
  mjModel* model_ = nullptr;  // the worker's copy
  mjData* data_ = nullptr;
  std::unique_ptr<OffscreenRenderer> renderer_;  // made and used on the worker's thread
  std::unique_ptr<VideoWriter> video_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Job> ring_;      // queue slots, reused so a steady run allocates little
  std::size_t head_ = 0;       // next slot the worker takes
  std::size_t count_ = 0;      // slots filled and not yet taken
  bool busy_ = false;          // the worker is rendering a taken job
  bool stopping_ = false;
  bool started_ = false;       // the worker made its renderer (or failed to)
  std::exception_ptr error_;
  RenderWorkerStats stats_;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace s4c::sim
