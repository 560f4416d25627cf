#include <s4c/controller/io/atomic_file.h>

#include <s4c/controller/common.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace s4c {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  struct stat st {};
  in_place_ = ::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  if (in_place_ && S_ISDIR(st.st_mode)) throw Error(path_ + ": cannot write the file: it is a directory");
  temporary_ = in_place_ ? path_ : path_ + ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw Error(path_ + ": cannot create " + temporary_ + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() { Discard(); }

void AtomicFile::Discard() noexcept {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  if (!committed_ && !in_place_ && !temporary_.empty()) std::remove(temporary_.c_str());
  committed_ = true;  // nothing left to clean up
}

void AtomicFile::Fail(const std::string& what, int error) {
  Discard();
  throw Error(path_ + ": " + what + ": " + std::strerror(error ? error : EIO) + " (the file was not written)");
}

void AtomicFile::Write(const void* data, std::size_t size) {
  if (!file_) throw Error(path_ + ": write after the file was closed");
  errno = 0;
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) Fail("write failed", errno);
}

void AtomicFile::Printf(const char* format, ...) {
  if (!file_) throw Error(path_ + ": write after the file was closed");
  std::va_list args;
  va_start(args, format);
  errno = 0;
  const int n = std::vfprintf(file_, format, args);
  va_end(args);
  if (n < 0) Fail("write failed", errno);
}

void AtomicFile::Commit() {
  if (!file_) throw Error(path_ + ": committed twice");
  // A failed buffered write may have set only the stream's error flag; errno then still holds
  // its reason, or the flush below repeats the failure and sets it.
  errno = 0;
  if (std::ferror(file_)) Fail("write failed", errno);
  if (std::fflush(file_) != 0) Fail("write failed", errno);
  // Delayed allocation and network filesystems report a full disk only at fsync or close. A
  // device or FIFO written in place has nothing to sync (and may refuse fsync).
  if (!in_place_ && ::fsync(::fileno(file_)) != 0) Fail("sync failed", errno);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) Fail("close failed", errno);
  if (!in_place_ && std::rename(temporary_.c_str(), path_.c_str()) != 0) Fail("rename of " + temporary_ + " failed", errno);
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.Write(content);
  f.Commit();
}

}  // namespace s4c
