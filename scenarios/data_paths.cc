#include <s4c/scenarios/data_paths.h>

#include <s4c/controller/common.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef S4C_INSTALL_FULL_DATADIR
#define S4C_INSTALL_FULL_DATADIR "/usr/local/share/s4c"
#endif

namespace s4c::scenarios {
namespace fs = std::filesystem;
namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : "";
}

// <directory of this program>/../share/s4c, or "" if the program's path is unknown or the
// folder does not exist.
std::string BesideProgram() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path dir = (exe.parent_path().parent_path() / "share" / "s4c").lexically_normal();
  return fs::is_directory(dir, ec) ? dir.string() : "";
}

}  // namespace

namespace {
std::string& ProgramDataDir() {
  static std::string dir;
  return dir;
}
}  // namespace

void SetDataDir(const std::string& dir) { ProgramDataDir() = dir; }

std::string DataDir() {
  if (std::string env = Env("S4C_DATA"); !env.empty()) return env;
  if (!ProgramDataDir().empty()) return ProgramDataDir();
  static const std::string beside = BesideProgram();
  return beside.empty() ? S4C_INSTALL_FULL_DATADIR : beside;
}

std::string ModelsDir() {
  if (std::string env = Env("S4C_MODELS"); !env.empty()) return env;
  return (fs::path(DataDir()) / "models").string();
}

std::string ModelPath(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (p.empty()) throw ConfigError("expected a file name, found an empty one");
  if (p.is_absolute()) {
    if (fs::exists(p, ec)) return p.string();
    throw ConfigError(path + ": file not found");
  }
  if (fs::exists(p, ec)) return p.string();
  const fs::path tried[] = {fs::path(ModelsDir()) / p, fs::path(DataDir()) / p};
  for (const fs::path& t : tried)
    if (fs::exists(t, ec)) return t.lexically_normal().string();
  throw ConfigError(path + ": file not found; looked for it in the working directory (" +
                    fs::current_path(ec).string() + "), in " + ModelsDir() + " and in " + DataDir());
}

std::string ScriptPath(const std::string& name) { return (fs::path(DataDir()) / "scripts" / name).string(); }

std::string DataLookupNote() {
  return "Model and scenario files are looked up as given (relative to the working directory), then in " +
         ModelsDir() + " (or $S4C_MODELS), then in " + DataDir() + " (or $S4C_DATA; e.g. scenarios/*.yaml).";
}

}  // namespace s4c::scenarios
