#include <s4c/controller/run/log.h>

#include <s4c/controller/io/atomic_file.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <fcntl.h>
#include <unistd.h>

namespace s4c {
namespace {

std::string Header(const LogChannel& c, int column) {
  const std::string unit = "[" + c.unit + "]";
  return c.labels.size() == 1 && c.labels[0].empty() ? c.name + unit : c.name + "." + c.labels[column] + unit;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kNoChunk = std::numeric_limits<std::size_t>::max();

std::string Mb(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.0f MB", bytes / 1e6);
  return s;
}

}  // namespace

// The spill file: created with mkstemp and unlinked at once, so the disk space returns to the
// system when the log (or the process) goes, however it ends.
struct Log::SpillFile {
  int fd = -1;
  std::string path;
  ~SpillFile() {
    if (fd >= 0) ::close(fd);
  }
  // false (errno set) unless all `bytes` were written at `offset`.
  bool Write(const void* data, std::size_t bytes, long long offset) const {
    const char* p = static_cast<const char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::pwrite(fd, p, bytes, static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (n == 0) errno = EIO;
        return false;
      }
      p += n, bytes -= static_cast<std::size_t>(n), offset += n;
    }
    return true;
  }
  bool Read(void* data, std::size_t bytes, long long offset) const {
    char* p = static_cast<char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::pread(fd, p, bytes, static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (n == 0) errno = EIO;  // shorter than what was spilled
        return false;
      }
      p += n, bytes -= static_cast<std::size_t>(n), offset += n;
    }
    return true;
  }
};

Log::Log() = default;
Log::~Log() = default;
Log::Log(Log&&) noexcept = default;
Log& Log::operator=(Log&&) noexcept = default;

int Log::Add(LogChannel c) {
  if (reserved_) throw ConfigError("log: channel '" + c.name + "' added after the log was reserved");
  if (Find(c.name) >= 0) throw ConfigError("log: channel '" + c.name + "' appears twice");
  if (c.labels.empty()) throw ConfigError("log: channel '" + c.name + "' has no columns");
  channels_.push_back(std::move(c));
  data_.emplace_back();
  return static_cast<int>(channels_.size()) - 1;
}

int Log::AddJoints(const std::string& name, const std::string& unit, int joints, const std::string& description) {
  std::vector<std::string> labels;
  for (int j = 1; j <= joints; ++j) labels.push_back("J" + std::to_string(j));
  return Add({name, unit, description, labels});
}

int Log::AddScalar(const std::string& name, const std::string& unit, const std::string& description) {
  return Add({name, unit, description, {""}});
}

int Log::AddColumns(const std::string& name, const std::string& unit, const std::vector<std::string>& labels,
                    const std::string& description) {
  return Add({name, unit, description, labels});
}

void Log::Reserve(std::size_t rows) {
  for (std::size_t c = 0; c < channels_.size(); ++c) data_[c].assign(rows * channels_[c].labels.size(), kUnset);
  offset_.assign(channels_.size(), 0);
  for (std::size_t c = 1; c < channels_.size(); ++c) offset_[c] = offset_[c - 1] + channels_[c - 1].labels.size();
  cache_.assign(channels_.size(), {});
  cached_chunk_.assign(channels_.size(), kNoChunk);
  spill_.reset();
  capacity_ = chunk_rows_ = rows;
  rows_ = dropped_ = spilled_ = 0;
  reserved_ = true;
}

void Log::ReserveSpilling(std::size_t rows, std::size_t chunk_rows, const std::string& dir) {
  if (chunk_rows == 0) throw ConfigError("log: a spilling log needs a chunk of at least one row");
  if (rows <= chunk_rows || channels_.empty()) return Reserve(rows);
  Reserve(0);
  for (std::size_t c = 0; c < channels_.size(); ++c) data_[c].assign(chunk_rows * channels_[c].labels.size(), kUnset);
  capacity_ = rows;
  chunk_rows_ = chunk_rows;
  const char* tmp = std::getenv("TMPDIR");
  std::string name = (!dir.empty() ? dir : tmp && *tmp ? std::string(tmp) : std::string("/tmp")) + "/s4c-log-XXXXXX";
  auto file = std::make_unique<SpillFile>();
  file->fd = ::mkstemp(name.data());
  if (file->fd < 0)
    throw Error(name + ": cannot create the log's spill file (" + std::strerror(errno) + "); it needs about " +
                Mb(static_cast<double>(rows) * static_cast<double>(offset_.empty() ? 0 : offset_.back() + channels_.back().labels.size()) * 8) +
                " of disk (set TMPDIR to a folder with room)");
  ::unlink(name.c_str());
  file->path = name;
  spill_ = std::move(file);
}

bool Log::Spill() {
  if (!spill_ || rows_ - spilled_ < chunk_rows_) return false;
  const std::size_t chunk = spilled_ / chunk_rows_;
  for (int c = 0; c < channel_count(); ++c)
    if (!spill_->Write(data_[c].data(), data_[c].size() * sizeof(double), BlockOffset(chunk, c))) {
      const int err = errno;
      const std::size_t width = offset_.back() + channels_.back().labels.size();
      throw Error(spill_->path + ": cannot spill the log (" + std::strerror(err) + ") after " + Mb(static_cast<double>(spilled_bytes())) +
                  "; the run needs about " + Mb(static_cast<double>(capacity_) * static_cast<double>(width) * 8) +
                  " of disk for its " + std::to_string(capacity_) + " rows (set TMPDIR to a folder with room)");
    }
  spilled_ += chunk_rows_;
  for (auto& d : data_) std::fill(d.begin(), d.end(), kUnset);
  return true;
}

bool Log::NewRow() noexcept {
  // A drop is final: rows after a gap would look contiguous in time.
  if (dropped_ > 0 || rows_ >= capacity_ || rows_ - spilled_ >= chunk_rows_) {
    ++dropped_;
    return false;
  }
  ++rows_;
  return true;
}

double* Log::CurrentRow(int channel) noexcept {
  if (dropped_ > 0 || rows_ == 0 || channel < 0 || channel >= static_cast<int>(channels_.size())) return nullptr;
  return data_[channel].data() + (rows_ - 1 - spilled_) * channels_[channel].labels.size();
}

long long Log::BlockOffset(std::size_t chunk, int c) const noexcept {
  const std::size_t width = offset_.back() + channels_.back().labels.size();
  return static_cast<long long>((chunk * width + offset_[c]) * chunk_rows_ * sizeof(double));
}

// The cache makes even the const readers unsafe to call from two threads at once; every reader
// of a log today runs after the loop, on the thread that ran it.
const double* Log::CachedBlock(int c, std::size_t chunk) const {
  if (cached_chunk_[c] != chunk) {
    cache_[c].resize(chunk_rows_ * channels_[c].labels.size());
    cached_chunk_[c] = kNoChunk;
    if (!spill_->Read(cache_[c].data(), cache_[c].size() * sizeof(double), BlockOffset(chunk, c)))
      throw Error(spill_->path + ": cannot read the log back (" + std::strerror(errno) + ")");
    cached_chunk_[c] = chunk;
  }
  return cache_[c].data();
}

double Log::Value(int channel, std::size_t row, int column) const {
  const std::size_t w = channels_[channel].labels.size();
  if (row >= spilled_) return data_[channel][(row - spilled_) * w + column];
  return CachedBlock(channel, row / chunk_rows_)[(row % chunk_rows_) * w + column];
}

void Log::SetAt(int channel, std::size_t row, int column, double value) {
  const std::size_t w = channels_[channel].labels.size();
  if (row >= spilled_) {
    data_[channel][(row - spilled_) * w + column] = value;
    return;
  }
  const std::size_t chunk = row / chunk_rows_, at = (row % chunk_rows_) * w + column;
  if (!spill_->Write(&value, sizeof value, BlockOffset(chunk, channel) + static_cast<long long>(at * sizeof(double))))
    throw Error(spill_->path + ": cannot update the spilled log (" + std::strerror(errno) + ")");
  if (cached_chunk_[channel] == chunk) cache_[channel][at] = value;
}

Log::Series Log::Values(int channel, std::size_t begin, std::size_t count) const {
  const std::size_t end = std::min(rows_, begin + std::min(count, rows_));
  begin = std::min(begin, end);
  const std::size_t w = channels_[channel].labels.size();
  Series out(static_cast<Eigen::Index>(end - begin), static_cast<Eigen::Index>(w));
  double* to = out.data();
  for (std::size_t r = begin; r < end;) {
    const double* from;
    std::size_t n;
    if (r >= spilled_) {
      from = data_[channel].data() + (r - spilled_) * w;
      n = end - r;
    } else {
      from = CachedBlock(channel, r / chunk_rows_) + (r % chunk_rows_) * w;
      n = std::min(chunk_rows_ - r % chunk_rows_, std::min(end, spilled_) - r);
    }
    std::copy(from, from + n * w, to);
    to += n * w;
    r += n;
  }
  return out;
}

std::size_t Log::resident_bytes() const noexcept {
  std::size_t bytes = 0;
  for (const auto& d : data_) bytes += d.capacity() * sizeof(double);
  for (const auto& d : cache_) bytes += d.capacity() * sizeof(double);
  return bytes;
}

std::size_t Log::spilled_bytes() const noexcept {
  return offset_.empty() ? 0 : spilled_ * (offset_.back() + channels_.back().labels.size()) * sizeof(double);
}

const std::string& Log::spill_path() const noexcept {
  static const std::string kNone;
  return spill_ ? spill_->path : kNone;
}

void Log::Set(int channel, double value) noexcept {
  if (double* row = CurrentRow(channel)) row[0] = value;
}

int Log::Find(const std::string& name) const noexcept {
  for (std::size_t c = 0; c < channels_.size(); ++c)
    if (channels_[c].name == name) return static_cast<int>(c);
  return -1;
}

int Log::Index(const std::string& name) const {
  const int i = Find(name);
  if (i >= 0) return i;
  std::string names;
  for (const auto& c : channels_) names += (names.empty() ? "" : ", ") + c.name;
  throw ConfigError("log: no channel '" + name + "' (channels: " + names + ")");
}

void WriteCsv(const Log& log, const std::string& path) {
  AtomicFile f(path);
  std::string line;
  char number[32];
  bool first = true;
  for (int c = 0; c < log.channel_count(); ++c)
    for (int k = 0; k < log.width(c); ++k) {
      line += (first ? "" : ",") + Header(log.channel(c), k);
      first = false;
    }
  line += '\n';
  f.Write(line);
  for (std::size_t r = 0; r < log.rows(); ++r) {
    line.clear();
    first = true;
    for (int c = 0; c < log.channel_count(); ++c)
      for (int k = 0; k < log.width(c); ++k) {
        const double v = log.Value(c, r, k);
        if (!first) line += ',';
        if (!std::isnan(v)) line.append(number, static_cast<std::size_t>(std::snprintf(number, sizeof number, "%.10g", v)));
        first = false;
      }
    line += '\n';
    f.Write(line);
  }
  f.Commit();
}

void WriteJson(const Log& log, const std::string& path) {
  AtomicFile f(path);
  f.Printf("{\"rows\": %zu, \"channels\": [", log.rows());
  for (int c = 0; c < log.channel_count(); ++c) {
    const LogChannel& ch = log.channel(c);
    f.Printf("%s\n {\"name\": %s, \"unit\": %s, \"description\": %s, \"labels\": [", c ? "," : "",
                 JsonString(ch.name).c_str(), JsonString(ch.unit).c_str(), JsonString(ch.description).c_str());
    for (std::size_t k = 0; k < ch.labels.size(); ++k)
      f.Printf("%s%s", k ? ", " : "", JsonString(ch.labels[k]).c_str());
    f.Printf("], \"values\": [");
    for (std::size_t r = 0; r < log.rows(); ++r) {
      f.Printf("%s[", r ? ", " : "");
      for (int k = 0; k < log.width(c); ++k) {
        const double v = log.Value(c, r, k);
        if (std::isfinite(v)) f.Printf("%s%.10g", k ? ", " : "", v);
        else f.Printf("%snull", k ? ", " : "");
      }
      f.Write("]");
    }
    f.Printf("]}");
  }
  f.Printf("\n]}\n");
  f.Commit();
}

std::string DescribeChannels(const Log& log) {
  std::string md = "| columns | unit | what |\n|---|---|---|\n";
  for (int c = 0; c < log.channel_count(); ++c) {
    const LogChannel& ch = log.channel(c);
    std::string cols = Header(ch, 0);
    if (ch.labels.size() > 1) cols += " .. " + Header(ch, static_cast<int>(ch.labels.size()) - 1);
    md += "| `" + cols + "` | " + ch.unit + " | " + ch.description + " |\n";
  }
  return md;
}

}  // namespace s4c
