#include <s4c/controller/io/input_size.h>

#include <s4c/controller/limits.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace s4c {

std::string InputSizeProblem(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes <= limits::kMaxInputFileBytes) return "";
  // A person reads MiB; the exact byte counts stay for whoever compares against `ls -l`.
  char mib[32];
  std::snprintf(mib, sizeof mib, "%.1f", static_cast<double>(bytes) / (1u << 20));
  return path + ": the " + what + " is " + mib + " MiB (" + std::to_string(bytes) + " bytes); expected at most " +
         std::to_string(limits::kMaxInputFileBytes >> 20) + " MiB (" + std::to_string(limits::kMaxInputFileBytes) +
         " bytes, docs/configuration.md)";
}

}  // namespace s4c
