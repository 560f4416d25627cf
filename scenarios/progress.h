#pragma once
// Progress of a long run (evaluate, sweep, door, identify, reproduce) on stderr, with an ETA.
// On a terminal it is one line rewritten in place (\r); otherwise (a log file, a pipe) every
// update is a line of its own, so a log reads as a list of steps rather than one 10,000-character
// line. Not for the real-time step.

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace s4c::scenarios {

class Progress {
 public:
  /// `what` prefixes every line (e.g. "evaluate"). `terminal`: rewrite one line in place; by
  /// default, whether `out` is a terminal.
  explicit Progress(std::string what, std::FILE* out = stderr);
  Progress(std::string what, std::FILE* out, bool terminal);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` of `total` steps finished; `label` says what is being done. The ETA assumes the
  /// remaining steps take as long as the finished ones did on average.
  void Update(int done, int total, const std::string& label);
  /// `fraction` (0..1) of the work finished, with a free-form label.
  void Update(double fraction, const std::string& label);
  /// A message of its own line (on a terminal, above the progress line).
  void Note(const std::string& message);
  /// Ends the progress line (newline on a terminal); idempotent.
  void Finish();

  /// Callbacks of the runners' progress shapes, forwarding to this reporter.
  std::function<void(int, int, const std::string&)> Steps();
  std::function<void(int, int)> Count(const std::string& label);

  double elapsed() const;
  /// "12 s", "3 min 05 s", "1 h 02 min".
  static std::string Duration(double seconds);

 private:
  void Print(const std::string& line);
  std::string what_;
  std::FILE* out_;
  bool terminal_;
  bool open_ = false;  // a \r line is on screen
  size_t width_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace s4c::scenarios
