#include <s4c/sim/render_worker.h>

#include <s4c/controller/common.h>

#include <algorithm>
#include <chrono>
#include <utility>

namespace s4c::sim {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CopyInto(std::vector<mjtNum>* to, const mjtNum* from, int n) { to->assign(from, from + n); }

}  // namespace

RenderWorker::RenderWorker(const mjModel* model, const RenderWorkerOptions& options) : options_(options) {
  if (model == nullptr) throw Error("RenderWorker: model is null");
  if (options_.queue < 1) throw Error("RenderWorker: queue must hold at least 1 frame, found " + std::to_string(options_.queue));
  model_ = mj_copyModel(nullptr, model);
  if (model_ == nullptr) throw Error("RenderWorker: mj_copyModel failed (out of memory?)");
  data_ = mj_makeData(model_);
  if (data_ == nullptr) {
    mj_deleteModel(model_);
    throw Error("RenderWorker: mj_makeData failed (out of memory?)");
  }
  ring_.resize(static_cast<std::size_t>(options_.queue));
  try {
    if (!options_.threaded) {
      renderer_ = std::make_unique<OffscreenRenderer>(model_, options_.width, options_.height, options_.passes);
      started_ = true;
      return;
    }
    thread_ = std::thread([this] { Run(); });
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return started_; });
    if (error_) {
      const std::exception_ptr e = error_;
      lock.unlock();
      thread_.join();
      std::rethrow_exception(e);
    }
  } catch (...) {
    renderer_.reset();
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
}

RenderWorker::~RenderWorker() {
  Stop();
  video_.reset();  // a video that Finish did not close leaves no file under its name
  renderer_.reset();
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void RenderWorker::Stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void RenderWorker::OpenVideo(const std::string& path, double fps) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stats_.video_frames > 0 || count_ > 0 || busy_)
    throw Error(path + ": RenderWorker::OpenVideo after frames were submitted");
  video_ = std::make_unique<VideoWriter>(path, options_.width, options_.height, fps);
}

void RenderWorker::SubmitStill(const mjData* data, const std::string& camera, const TextOverlay& overlay,
                               const std::string& file) {
  if (file.empty()) throw Error("RenderWorker::SubmitStill: no file named for the '" + camera + "' still");
  Submit(data, camera, overlay, file);
}

void RenderWorker::SubmitFrame(const mjData* data, const std::string& camera, const TextOverlay& overlay) {
  if (!video_) throw Error("RenderWorker::SubmitFrame: no video is open (OpenVideo)");
  Submit(data, camera, overlay, std::string());
}

void RenderWorker::Submit(const mjData* data, const std::string& camera, const TextOverlay& overlay,
                          const std::string& file) {
  if (finished_) throw Error("RenderWorker: frame submitted after Finish");
  CheckCamera(model_, camera);
  Rethrow();
  const std::size_t capacity = ring_.size();
  std::size_t slot = 0;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (count_ == capacity) {
      const auto t0 = std::chrono::steady_clock::now();
      changed_.wait(lock, [&] { return count_ < capacity || error_; });
      ++stats_.waits;
      stats_.waited += Since(t0);
    }
    if (error_) std::rethrow_exception(error_);
    slot = (head_ + count_) % capacity;
  }
  // The worker touches only slots it has been handed (head_ .. head_ + count_), so this one is
  // the caller's until count_ grows.
  Job& job = ring_[slot];
  CopyInto(&job.qpos, data->qpos, model_->nq);
  CopyInto(&job.qvel, data->qvel, model_->nv);
  CopyInto(&job.act, data->act, model_->na);
  CopyInto(&job.mocap_pos, data->mocap_pos, 3 * model_->nmocap);
  CopyInto(&job.mocap_quat, data->mocap_quat, 4 * model_->nmocap);
  job.time = data->time;
  job.camera = camera;
  job.file = file;
  job.overlay = overlay;
  if (!options_.threaded) {
    try {
      Execute(job);
    } catch (...) {
      error_ = std::current_exception();
      throw;
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
  }
  changed_.notify_all();
}

void RenderWorker::Run() {
  // The OpenGL context is current on the thread that creates it: this one.
  try {
    renderer_ = std::make_unique<OffscreenRenderer>(model_, options_.width, options_.height, options_.passes);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
    started_ = true;
    changed_.notify_all();
    return;
  }
  Job current;
  std::unique_lock<std::mutex> lock(mutex_);
  started_ = true;
  changed_.notify_all();
  for (;;) {
    changed_.wait(lock, [this] { return count_ > 0 || stopping_; });
    if (stopping_) break;  // Finish drained the queue first; otherwise the run is being abandoned
    // Swapping keeps the buffers circulating: the slot gets the previous job's vectors.
    std::swap(current, ring_[head_]);
    head_ = (head_ + 1) % ring_.size();
    --count_;
    busy_ = !error_;
    changed_.notify_all();
    if (error_) continue;  // after the first error, later frames are dropped (the caller throws)
    lock.unlock();
    std::exception_ptr failed;
    try {
      Execute(current);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    if (failed && !error_) error_ = failed;
    busy_ = false;
    changed_.notify_all();
  }
  renderer_.reset();  // the context is freed on its own thread
}

void RenderWorker::Execute(Job& job) {
  auto t0 = std::chrono::steady_clock::now();
  std::copy(job.qpos.begin(), job.qpos.end(), data_->qpos);
  std::copy(job.qvel.begin(), job.qvel.end(), data_->qvel);
  std::copy(job.act.begin(), job.act.end(), data_->act);
  std::copy(job.mocap_pos.begin(), job.mocap_pos.end(), data_->mocap_pos);
  std::copy(job.mocap_quat.begin(), job.mocap_quat.end(), data_->mocap_quat);
  data_->time = job.time;
  // What mjv_updateScene reads: body, geom and site poses, cameras and lights, tendon paths.
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  mj_camlight(model_, data_);
  mj_tendon(model_, data_);
  const double kinematics = Since(t0);
  renderer_->SetPasses(job.file.empty() ? options_.video_passes : options_.passes);
  const Image image = renderer_->Render(data_, job.camera, job.overlay);
  t0 = std::chrono::steady_clock::now();
  if (!job.file.empty()) {
    WritePng(job.file, image);
  } else {
    video_->Write(image);
  }
  const double wrote = Since(t0);
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.kinematics += kinematics;
  stats_.renderer = renderer_->times();
  if (!job.file.empty()) {
    stats_.png += wrote;
    ++stats_.stills;
  } else {
    stats_.video += wrote;
    ++stats_.video_frames;
  }
}

void RenderWorker::Rethrow() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void RenderWorker::Finish() {
  if (finished_) return;
  finished_ = true;
  if (options_.threaded) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return (count_ == 0 && !busy_) || !thread_.joinable(); });
    }
    Stop();
  }
  Rethrow();
  if (video_) {
    const auto t0 = std::chrono::steady_clock::now();
    video_->Close();  // ffmpeg finishes encoding and the file is renamed into place
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.video += Since(t0);
  }
}

RenderWorkerStats RenderWorker::stats() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace s4c::sim
