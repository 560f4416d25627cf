#pragma once
// One columnar log for every run: named channels of any width (a joint vector, a 3-vector, a
// scalar, or named columns), preallocated before the run so that appending a row costs no
// allocation and no I/O in the loop; written out after the run as CSV or JSON.
//
// CSV layout (WriteCsv): one row per control cycle; one column per channel entry, headed
// `<channel>.<label>[<unit>]`, e.g. `t[s]`, `q_l.J2[rad]`, `hand_force.z[N]`; a scalar channel's
// header is `<channel>[<unit>]`. Values print with 10 significant digits; a value never set in a
// row is empty. DescribeChannels lists what each channel is.

#include <s4c/controller/common.h>

#include <Eigen/Core>

#include <algorithm>

#include <string>
#include <vector>

namespace s4c {

/// One named channel: `labels.size()` numbers per row, with a unit.
struct LogChannel {
  std::string name;                 ///< e.g. "q_l"
  std::string unit;                 ///< e.g. "rad", "N m"; "1" for counts and flags
  std::string description;          ///< what it is (one line)
  std::vector<std::string> labels;  ///< per column: J1..Jn for joint channels, x y z, or names
};

class Log {
 public:
  using View = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

  /// A channel of `joints` columns labelled J1..J<joints>. Configure time: channels are added
  /// before Reserve. Returns its index. Throws ConfigError on a duplicate name or after Reserve.
  int AddJoints(const std::string& name, const std::string& unit, int joints, const std::string& description);
  /// A channel of one column.
  int AddScalar(const std::string& name, const std::string& unit, const std::string& description);
  /// A channel with named columns (e.g. {"x", "y", "z"}).
  int AddColumns(const std::string& name, const std::string& unit, const std::vector<std::string>& labels,
                 const std::string& description);
  /// Allocates room for `rows` rows (every value unset). Configure time.
  void Reserve(std::size_t rows);

  /// Starts the next row; false (and the row counted as dropped) when the log is full, after
  /// which Set does nothing. Real-time safe.
  bool NewRow() noexcept;
  /// Sets the current row's value(s) of `channel`: as many entries as the channel has columns
  /// (a shorter vector leaves the rest unset). Real-time safe; ignores a bad channel index.
  void Set(int channel, double value) noexcept;
  template <class Derived>
  void Set(int channel, const Eigen::MatrixBase<Derived>& v) noexcept {
    double* row = CurrentRow(channel);
    if (!row) return;
    const int n = std::min<int>(static_cast<int>(v.size()), width(channel));
    for (int i = 0; i < n; ++i) row[i] = v(i);
  }

  std::size_t rows() const noexcept { return rows_; }
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t dropped() const noexcept { return dropped_; }
  int channel_count() const noexcept { return static_cast<int>(channels_.size()); }
  const LogChannel& channel(int i) const { return channels_[i]; }
  int width(int channel) const noexcept { return static_cast<int>(channels_[channel].labels.size()); }
  /// Index of the channel `name`, or -1.
  int Find(const std::string& name) const noexcept;
  /// Index of the channel `name`; throws ConfigError listing the channels if absent.
  int Index(const std::string& name) const;
  /// The recorded values of a channel: rows() x width. Unset values are NaN.
  View Values(int channel) const noexcept;
  View Values(const std::string& name) const { return Values(Index(name)); }
  /// Overwrites a recorded value: for what is known only once the run is over (not for the
  /// real-time path, which writes through Set).
  void SetAt(int channel, std::size_t row, int column, double value) noexcept {
    data_[channel][row * channels_[channel].labels.size() + column] = value;
  }
  double Value(int channel, std::size_t row, int column = 0) const noexcept {
    return data_[channel][row * channels_[channel].labels.size() + column];
  }

 private:
  int Add(LogChannel c);
  double* CurrentRow(int channel) noexcept;

  std::vector<LogChannel> channels_;
  std::vector<std::vector<double>> data_;  // per channel, row-major, capacity x width
  std::size_t rows_ = 0, capacity_ = 0, dropped_ = 0;
  bool reserved_ = false;
};

/// Writes the log as CSV (layout above), atomically (io/atomic_file.h): complete or absent.
/// Throws Error naming the path and the reason if it cannot be written.
void WriteCsv(const Log& log, const std::string& path);
/// Writes the log as JSON: {"rows": n, "channels": [{"name", "unit", "description", "labels",
/// "values": [[row 0], [row 1], ...]}]}; unset values are null. Throws Error naming the path.
void WriteJson(const Log& log, const std::string& path);
/// The channels as a Markdown table (column headers as in the CSV, unit, description).
std::string DescribeChannels(const Log& log);

}  // namespace s4c
