#include <s4c/scenarios/progress.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace s4c::scenarios {

Progress::Progress(std::string what, std::FILE* out) : Progress(std::move(what), out, isatty(fileno(out)) == 1) {}

Progress::Progress(std::string what, std::FILE* out, bool terminal)
    : what_(std::move(what)), out_(out), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { Finish(); }

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char b[48];
  if (s < 60)
    std::snprintf(b, sizeof(b), "%ld s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof(b), "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(b, sizeof(b), "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  return b;
}

void Progress::Update(int done, int total, const std::string& label) {
  const double fraction = total > 0 ? static_cast<double>(done) / total : 1.0;
  Update(fraction, std::to_string(done) + "/" + std::to_string(total) + (label.empty() ? "" : " " + label));
}

void Progress::Update(double fraction, const std::string& label) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double t = elapsed();
  std::string eta = "ETA ?";
  if (fraction >= 1.0)
    eta = "done";
  else if (fraction > 0)
    eta = "ETA " + Duration(t * (1.0 - fraction) / fraction);
  char pct[16];
  std::snprintf(pct, sizeof(pct), "%3.0f %%", 100.0 * fraction);
  Print(what_ + " " + pct + " " + label + " (" + Duration(t) + ", " + eta + ")");
}

void Progress::Note(const std::string& message) {
  if (terminal_ && open_) {
    std::fprintf(out_, "\r%-*s\r", static_cast<int>(width_), "");
    open_ = false;
  }
  std::fprintf(out_, "%s\n", message.c_str());
  std::fflush(out_);
}

void Progress::Print(const std::string& line) {
  if (terminal_) {
    // Pad to the widest line so far, so that nothing of a longer one remains.
    width_ = std::max(width_, line.size());
    std::fprintf(out_, "\r%-*s", static_cast<int>(width_), line.c_str());
    open_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void Progress::Finish() {
  if (terminal_ && open_) {
    std::fprintf(out_, "\n");
    std::fflush(out_);
  }
  open_ = false;
}

std::function<void(int, int, const std::string&)> Progress::Steps() {
  return [this](int done, int total, const std::string& label) { Update(done, total, label); };
}

std::function<void(int, int)> Progress::Count(const std::string& label) {
  return [this, label](int done, int total) { Update(done, total, label); };
}

}  // namespace s4c::scenarios
