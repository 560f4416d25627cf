#pragma once
// Running a command as a user would, for the tests of the s4c program. Header-only.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace s4c::testing {

struct CommandResult {
  int code;         ///< exit status
  std::string out;  ///< stdout and stderr together
};

/// Runs `command` with /bin/sh, capturing stdout and stderr together.
inline CommandResult RunCommand(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), &pclose);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), out};
}

/// Runs the built s4c program with `args`.
inline CommandResult RunS4c(const std::string& args) { return RunCommand(std::string(S4C_S4C_BINARY) + " " + args); }

}  // namespace s4c::testing
