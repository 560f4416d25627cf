#include <s4c/controller/run/log.h>

#include <s4c/controller/io/atomic_file.h>

#include <cmath>
#include <cstdio>
#include <limits>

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

}  // namespace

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
  for (std::size_t c = 0; c < channels_.size(); ++c)
    data_[c].assign(rows * channels_[c].labels.size(), std::numeric_limits<double>::quiet_NaN());
  capacity_ = rows;
  rows_ = dropped_ = 0;
  reserved_ = true;
}

bool Log::NewRow() noexcept {
  if (rows_ >= capacity_) {
    ++dropped_;
    return false;
  }
  ++rows_;
  return true;
}

double* Log::CurrentRow(int channel) noexcept {
  if (dropped_ > 0 || rows_ == 0 || channel < 0 || channel >= static_cast<int>(channels_.size())) return nullptr;
  return data_[channel].data() + (rows_ - 1) * channels_[channel].labels.size();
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

Log::View Log::Values(int channel) const noexcept {
  return View(data_[channel].data(), static_cast<Eigen::Index>(rows_),
              static_cast<Eigen::Index>(channels_[channel].labels.size()));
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
