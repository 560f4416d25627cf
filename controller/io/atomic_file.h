#pragma once
// Every file a program of s4c writes goes through AtomicFile, so that an output is either
// complete or absent: the bytes go to a temporary `<path>.tmp.<pid>` in the same directory
// (rename is atomic only within one filesystem), every write is checked, and Commit flushes,
// syncs, closes and renames it over the target. A full disk, a quota or an I/O error therefore
// throws an Error naming the file and the system's reason, and leaves neither a truncated file
// under the target's name nor a temporary behind. Configure time only: allocates, throws.
//
// A target that exists and is not a regular file (/dev/null, /dev/full, a FIFO) is written in
// place, still checked: renaming over a device would replace it.

#include <cstdio>
#include <string>
#include <string_view>

namespace s4c {

class AtomicFile {
 public:
  /// Creates the temporary for `path` (binary mode). Throws Error naming `path` if it cannot.
  explicit AtomicFile(std::string path);
  /// Without a successful Commit, closes and removes the temporary: the target is untouched.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes; throws Error naming the file on a failed write (e.g. ENOSPC).
  void Write(const void* data, std::size_t size);
  void Write(std::string_view text) { Write(text.data(), text.size()); }
  /// Appends formatted text, checked as Write.
  void Printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  /// The open stream, for a library that writes through a FILE* itself (libpng) or a thread
  /// that checks its own writes (hw/log_queue.cc). Commit checks its error flag.
  std::FILE* stream() noexcept { return file_; }
  /// Flushes, syncs and closes the temporary, then renames it over the target. Throws Error
  /// naming the file if any of that fails (the temporary is then removed). Once only.
  void Commit();

  const std::string& path() const noexcept { return path_; }
  /// Where the bytes go until Commit (the target itself when it is not a regular file).
  const std::string& temporary() const noexcept { return temporary_; }

 private:
  [[noreturn]] void Fail(const std::string& what, int error);
  void Discard() noexcept;

  std::string path_, temporary_;
  std::FILE* file_ = nullptr;
  bool in_place_ = false;
  bool committed_ = false;
};

/// Writes `content` to `path` through an AtomicFile. Throws Error naming `path`.
void WriteFileAtomically(const std::string& path, std::string_view content);

}  // namespace s4c
