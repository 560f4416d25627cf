#pragma once
// Checks every program of s4c (s4c, s4c-arm, s4c-relay) adds to its CLI11 options after
// declaring them, so that a mistyped flag value is refused as "<flag>: expected <type and
// range>, found '<text as typed>'". Header-only: it needs CLI11 and nothing of s4c's libraries.
// Configure time only.

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

namespace s4c::hw {

// CLI11's own conversion error ("Could not convert: --seed = -1") names neither the type nor
// its range, and a value out of the type's range would otherwise wrap or fail the same way. The
// type is read from CLI11's type name, which is the field's: INT (int), UINT (unsigned), FLOAT
// (double), also as list elements; a 64-bit field says so with ->type_name("UINT64") or
// "INT64". A field's own range (trials 1 to 100) stays its Validate's to state, after this.
inline std::string NumberProblem(const std::string& type, const std::string& text) {
  const bool is_int = type.rfind("INT", 0) == 0, is_uint = type.rfind("UINT", 0) == 0;
  const bool wide = type.find("64") != std::string::npos;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  bool ok = true;
  std::string expected = "a number";
  if (is_uint) {
    const unsigned long long max = wide ? std::numeric_limits<std::uint64_t>::max() : std::numeric_limits<unsigned>::max();
    const unsigned long long v = std::strtoull(begin, &end, 10);  // strtoull would wrap "-1"
    ok = text.find('-') == std::string::npos && errno == 0 && v <= max;
    expected = "a whole number 0 to " + std::to_string(max);
  } else if (is_int) {
    const long long min = wide ? std::numeric_limits<std::int64_t>::min() : std::numeric_limits<int>::min();
    const long long max = wide ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<int>::max();
    const long long v = std::strtoll(begin, &end, 10);
    ok = errno == 0 && v >= min && v <= max;
    expected = "a whole number " + std::to_string(min) + " to " + std::to_string(max);
  } else {
    std::strtod(begin, &end);  // nan, inf and huge values parse: the field's Validate refuses them
  }
  ok = ok && end != begin && *end == '\0';
  return ok ? "" : "expected " + expected + ", found '" + text + "'";
}

/// Adds NumberProblem as the first check of every numeric option of `app` and its subcommands.
inline void CheckNumericFlags(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type.rfind("INT", 0) != 0 && type.rfind("UINT", 0) != 0 && type.rfind("FLOAT", 0) != 0) continue;
    opt->check(CLI::Validator([type](std::string& text) { return NumberProblem(type, text); }, "", "number"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) CheckNumericFlags(*sub);
}

/// An empty path flag (`--out ""`) would otherwise reach a writer as a file named "" and fail as
/// "rename of .tmp.N failed"; refused up front, naming the flag. Path flags by name: --out,
/// --log, --config, --summary, --deployment, *-dir, *-file, *scene, *scenario, *-logs.
inline void RefuseEmptyPaths(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_positional()) continue;
    const std::string name = opt->get_name();
    auto ends = [&](const std::string& tail) {
      return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    const bool path = name == "--out" || name == "--log" || name == "--config" || name == "--summary" ||
                      name == "--deployment" || ends("-dir") || ends("-file") || ends("scene") || ends("scenario") ||
                      ends("-logs");
    if (!path) continue;
    opt->check(CLI::Validator([](std::string& text) { return text.empty() ? "expected a path, found ''" : ""; }, "", "path"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) RefuseEmptyPaths(*sub);
}

}  // namespace s4c::hw
