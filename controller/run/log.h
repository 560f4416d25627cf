#pragma once
// One columnar log for every run: named channels of any width (a joint vector, a 3-vector, a
// scalar, or named columns), preallocated before the run so that appending a row costs no
// allocation and no I/O in the loop; written out after the run as CSV or JSON.
//
// Memory: Reserve keeps every row in memory (for short runs and logs whose owner cannot step in
// between cycles). ReserveSpilling keeps one chunk of rows in memory; the loop's owner calls
// Spill() between cycles, which appends a full chunk to a temporary file (columnar, binary
// doubles: per chunk, each channel's rows x width block in channel order), so memory stays flat
// with duration and the disk holds 8 bytes per value (rows x total width x 8). The file is
// unlinked as soon as it is created, so nothing is left behind, even after a crash; readers
// (Value, Values, WriteCsv) read it back through a one-chunk cache per channel.
//
// CSV layout (WriteCsv): one row per control cycle; one column per channel entry, headed
// `<channel>.<label>[<unit>]`, e.g. `t[s]`, `q_l.J2[rad]`, `hand_force.z[N]`; a scalar channel's
// header is `<channel>[<unit>]`. Values print with 10 significant digits; a value never set in a
// row is empty. DescribeChannels lists what each channel is.

#include <s4c/controller/common.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <memory>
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
  /// A channel's recorded values (rows x width), read back into memory.
  using Series = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using View = Series;  // the name this had when it mapped the in-memory rows
  /// Rows a spilling log keeps in memory by default: 4.1 s at 500 Hz, ~0.75 MB for the door
  /// study's 46 columns.
  static constexpr std::size_t kDefaultChunkRows = 2048;

  Log();
  ~Log();
  Log(Log&&) noexcept;
  Log& operator=(Log&&) noexcept;

  /// A channel of `joints` columns labelled J1..J<joints>. Configure time: channels are added
  /// before Reserve. Returns its index. Throws ConfigError on a duplicate name or after Reserve.
  int AddJoints(const std::string& name, const std::string& unit, int joints, const std::string& description);
  /// A channel of one column.
  int AddScalar(const std::string& name, const std::string& unit, const std::string& description);
  /// A channel with named columns (e.g. {"x", "y", "z"}).
  int AddColumns(const std::string& name, const std::string& unit, const std::vector<std::string>& labels,
                 const std::string& description);
  /// Allocates room for `rows` rows (every value unset), all in memory. Configure time.
  void Reserve(std::size_t rows);
  /// Room for `rows` rows of which at most `chunk_rows` are held in memory; the rest go to a
  /// temporary file in `dir` ("" : $TMPDIR, else /tmp) when Spill() is called. With `rows` <=
  /// `chunk_rows` this is Reserve(rows) (no file). Configure time; throws Error naming the file
  /// if it cannot be created.
  void ReserveSpilling(std::size_t rows, std::size_t chunk_rows = kDefaultChunkRows, const std::string& dir = "");
  /// Between cycles, never in the real-time step: if the chunk in memory is full, appends it to
  /// the spill file and empties it; returns whether it wrote. Throws Error naming the file and
  /// the cause (e.g. "No space left on device") if the write fails: rows are never lost silently.
  /// A spilling log whose chunk is full and not spilled drops rows, as a full log does.
  bool Spill();

  /// Starts the next row; false (and the row counted as dropped) when the log is full (or its
  /// chunk is full and was not spilled), after which Set does nothing. Real-time safe.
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
  /// Bytes of values held in memory: the chunk (or all rows) plus the read-back caches.
  std::size_t resident_bytes() const noexcept;
  /// Bytes written to the spill file so far.
  std::size_t spilled_bytes() const noexcept;
  /// The spill file's name (already unlinked), "" if the log does not spill.
  const std::string& spill_path() const noexcept;
  int channel_count() const noexcept { return static_cast<int>(channels_.size()); }
  const LogChannel& channel(int i) const { return channels_[i]; }
  int width(int channel) const noexcept { return static_cast<int>(channels_[channel].labels.size()); }
  /// Index of the channel `name`, or -1.
  int Find(const std::string& name) const noexcept;
  /// Index of the channel `name`; throws ConfigError listing the channels if absent.
  int Index(const std::string& name) const;
  /// The recorded values of a channel: rows() x width, or `count` rows from `begin` (clipped to
  /// rows()). Unset values are NaN. After the run; throws Error naming the spill file if reading
  /// it back fails.
  Series Values(int channel) const { return Values(channel, 0, rows_); }
  Series Values(const std::string& name) const { return Values(Index(name)); }
  Series Values(int channel, std::size_t begin, std::size_t count) const;
  /// Overwrites a recorded value: for what is known only once the run is over (not for the
  /// real-time path, which writes through Set). Throws Error if the spill file cannot be written.
  void SetAt(int channel, std::size_t row, int column, double value);
  /// One recorded value. Throws Error if the spill file cannot be read.
  double Value(int channel, std::size_t row, int column = 0) const;

 private:
  struct SpillFile;
  int Add(LogChannel c);
  double* CurrentRow(int channel) noexcept;
  // Offset in the spill file of channel `c`'s block in chunk `chunk` [bytes].
  long long BlockOffset(std::size_t chunk, int c) const noexcept;
  // The cached block of chunk `chunk` of channel `c` (reading it if another is cached).
  const double* CachedBlock(int c, std::size_t chunk) const;

  std::vector<LogChannel> channels_;
  std::vector<std::vector<double>> data_;  // per channel, row-major, (chunk or capacity) x width
  std::vector<std::size_t> offset_;        // per channel, its first column in a row of all channels
  std::size_t rows_ = 0, capacity_ = 0, dropped_ = 0;
  std::size_t chunk_rows_ = 0;  // rows held in memory
  std::size_t spilled_ = 0;     // rows in the spill file (whole chunks), all before data_'s rows
  std::unique_ptr<SpillFile> spill_;
  mutable std::vector<std::vector<double>> cache_;  // per channel, one chunk read back
  mutable std::vector<std::size_t> cached_chunk_;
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
