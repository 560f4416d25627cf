#include <s4c/hw/log_queue.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace s4c::hw {

namespace {

// How long the writer's thread sleeps when the queue is empty: at 500 Hz, one row arrives
// every 2 ms, so 1 ms keeps the queue near empty without spinning a core.
constexpr auto kIdle = std::chrono::milliseconds(1);

}  // namespace

LogWriter::LogWriter(std::string path, std::vector<std::string> columns, std::size_t capacity)
    : path_(std::move(path)), columns_(columns.size()), queue_(capacity) {
  if (columns.empty() || columns.size() > static_cast<std::size_t>(LogRecord::kMaxValues))
    throw ConfigError(path_ + ": expected 1.." + std::to_string(LogRecord::kMaxValues) + " log columns, found " +
                      std::to_string(columns.size()));
  try {
    out_ = std::make_unique<AtomicFile>(path_);
  } catch (const Error& e) {
    throw ConfigError(e.what());  // a log that cannot be created is a deployment's mistake
  }
  file_ = out_->stream();
  // A large stdio buffer: the disk sees few big writes.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += "\n";
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size()) {
    error_ = errno;
    error_row_ = 0;
  }
  line_.resize(static_cast<std::size_t>(LogRecord::kMaxValues) * 26 + 2);
  thread_ = std::thread([this] { Drain(); });
}

LogWriter::~LogWriter() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
}

bool LogWriter::Push(const double* values, int count) noexcept {
  if (count != static_cast<int>(columns_)) {
    refused_.store(refused_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  LogRecord r;
  r.count = count;
  std::memcpy(r.values.data(), values, sizeof(double) * static_cast<std::size_t>(count));
  return queue_.Push(r);
}

bool LogWriter::Push(const LogRecord& record) noexcept {
  if (record.count != static_cast<int>(columns_)) {
    refused_.store(refused_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  return queue_.Push(record);
}

bool LogWriter::WriteRow(const LogRecord& r) {
  // %.17g: a double read back from the file is the double that was logged.
  char* p = line_.data();
  char* const end = line_.data() + line_.size();
  for (int i = 0; i < r.count; ++i) {
    const int n = std::snprintf(p, static_cast<std::size_t>(end - p), i ? ",%.17g" : "%.17g", r.values[static_cast<std::size_t>(i)]);
    p += n;
  }
  *p++ = '\n';
  const std::size_t size = static_cast<std::size_t>(p - line_.data());
  if (std::fwrite(line_.data(), 1, size, file_) != size) return false;
  return true;
}

void LogWriter::Drain() {
  LogRecord r;
  for (;;) {
    // Read the flag before draining: a row pushed before Close() set it is then drained below.
    const bool stopping = stop_.load(std::memory_order_acquire);
    bool any = false;
    while (queue_.Pop(&r)) {
      any = true;
      if (error_ != 0) continue;  // the file is broken; the rows are lost, and Close says so
      if (!WriteRow(r)) {
        error_ = errno ? errno : EIO;
        error_row_ = written_.load(std::memory_order_relaxed);
        continue;
      }
      written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    if (stopping) break;
    if (!any) std::this_thread::sleep_for(kIdle);
  }
  if (error_ == 0 && std::fflush(file_) != 0) {
    error_ = errno ? errno : EIO;
    error_row_ = written_.load(std::memory_order_relaxed);
  }
}

LogWriterReport LogWriter::Close() {
  if (!closed_) {
    closed_ = true;
    stop_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
    file_ = nullptr;
    std::string commit_error;
    if (error_ == 0) {
      try {
        out_->Commit();
      } catch (const Error& e) {
        commit_error = e.what();
      }
    }
    out_.reset();  // without a commit, removes the partial file
    if (!commit_error.empty())
      throw Error(commit_error + ": all " + std::to_string(written()) + " rows lost");
    if (error_ != 0)
      throw Error(path_ + ": writing the log failed after " + std::to_string(error_row_) + " rows: " +
                  std::strerror(error_) + " (the file was not written: all " + std::to_string(queue_.pushed()) +
                  " rows lost)");
  }
  return {written(), dropped(), refused()};
}

}  // namespace s4c::hw
