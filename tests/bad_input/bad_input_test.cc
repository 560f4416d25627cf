// The bad-input suite: every probe of tests/bad_input/probes.yaml (a mutation of a shipped
// file fed to its loader, or a command line of s4c) must be refused clearly, i.e. an s4c::Error
// or a non-zero exit whose text holds the probe's substrings (the file and line or the flag,
// the expected and the found value), or, for a valid-but-unusual input, load. Each probe runs
// in a child process under a time and memory bound, so hangs and crashes are counted.
//
// Probes for fixes made on other branches carry `needs: <area>`; the areas in the file's
// `pending:` list are skipped by the default test and shown apart by the table:
//   bad_input_test --table [--kind K] [--name TEXT] [--verbose]   (scripts/probe-bad-input)

#include "tests/bad_input/harness.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>

namespace s4c::testing::bad_input {
namespace {

const std::string kProbeFile = std::string(S4C_MODELS_DIR) + "/../tests/bad_input/probes.yaml";

struct Probe {
  std::string kind, name, file, loader, needs, why;
  std::string names;  // what a refusal names instead of the file's name
  std::vector<std::string> args;  // a command line of s4c (when no loader)
  YAML::Node mutation;            // the probe's own node: replace, append, text, ...
  std::vector<std::string> expect;
  bool accept = false;
  double timeout = 20.0;
  std::string value;  // {v}
};

struct ProbeSet {
  std::set<std::string> pending;
  std::vector<Probe> probes;
};

std::string Expand(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars)
    for (std::size_t at = s.find(k); at != std::string::npos; at = s.find(k, at + v.size())) s.replace(at, k.size(), v);
  return s;
}

std::vector<std::string> Strings(const YAML::Node& n) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsScalar()) return {n.as<std::string>()};
  for (const YAML::Node& e : n) out.push_back(e.as<std::string>());
  return out;
}

// Group keys a probe inherits: kind, file, load, needs, timeout.
Probe ReadProbe(const YAML::Node& p, const YAML::Node& group) {
  Probe probe;
  auto pick = [&](const char* key, const std::string& fallback = "") {
    if (p[key]) return p[key].as<std::string>();
    if (group[key]) return group[key].as<std::string>();
    return fallback;
  };
  probe.kind = pick("kind");
  probe.name = pick("name");
  probe.file = pick("file");
  probe.loader = pick("load");
  probe.needs = pick("needs");
  probe.why = pick("why");
  probe.names = pick("names");
  probe.timeout = std::stod(pick("timeout", "20"));
  probe.args = Strings(p["args"]);
  probe.expect = Strings(p["expect"]);
  probe.accept = p["accept"] && p["accept"].as<bool>();
  probe.mutation = p;
  return probe;
}

ProbeSet ReadProbes() {
  const YAML::Node root = YAML::LoadFile(kProbeFile);
  ProbeSet set;
  for (const std::string& a : Strings(root["pending"])) set.pending.insert(a);
  const YAML::Node generic = root["generic"];
  for (const YAML::Node& group : root["groups"]) {
    std::vector<YAML::Node> list;
    for (const YAML::Node& p : group["probes"]) list.push_back(p);
    // The generic mutations (missing, empty, binary, ...) of every file of the group's kind.
    for (const std::string& g : Strings(group["generic"]))
      for (const YAML::Node& p : generic[g]) list.push_back(p);
    const YAML::Node overrides = group["generic_needs"];  // name: area, for one kind's pending fix
    for (const YAML::Node& p : list) {
      const std::vector<std::string> values = Strings(p["values"]);
      for (std::size_t i = 0; i < std::max<std::size_t>(1, values.size()); ++i) {
        Probe probe = ReadProbe(p, group);
        if (overrides && overrides[probe.name]) probe.needs = overrides[probe.name].as<std::string>();
        if (!values.empty()) {
          probe.value = values[i];
          probe.name = Expand(probe.name, {{"{v}", probe.value}});
        }
        set.probes.push_back(probe);
      }
    }
  }
  return set;
}

// Seeded bytes that are not valid UTF-8 or YAML (NUL, control bytes, 0x80-0xff).
std::string Garbage(std::size_t n) {
  std::mt19937 rng(12);
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(rng() % 256));
  return s;
}

// The mutated text of the probe's file, or nullopt for "no file" (missing). Throws
// std::logic_error when the mutation does not apply (a stale probe), which fails the test.
std::optional<std::string> Mutate(const Probe& p, const std::string& original,
                                  const std::map<std::string, std::string>& vars) {
  const YAML::Node& m = p.mutation;
  if (m["missing"] && m["missing"].as<bool>()) return std::nullopt;
  std::string text = original;
  if (m["text"]) text = Expand(m["text"].as<std::string>(), vars);
  if (m["replace"]) {
    std::vector<std::pair<std::string, std::string>> pairs;
    if (m["replace"][0].IsSequence())
      for (const YAML::Node& r : m["replace"]) pairs.emplace_back(r[0].as<std::string>(), r[1].as<std::string>());
    else
      pairs.emplace_back(m["replace"][0].as<std::string>(), m["replace"][1].as<std::string>());
    for (const auto& [from_raw, to_raw] : pairs) {
      const std::string from = Expand(from_raw, vars), to = Expand(to_raw, vars);
      const std::size_t at = text.find(from);
      if (at == std::string::npos) throw std::logic_error("replace: '" + from + "' is not in " + p.file);
      text.replace(at, from.size(), to);
    }
  }
  if (m["drop"]) {  // every line holding the text
    const std::string what = Expand(m["drop"].as<std::string>(), vars);
    std::stringstream in(text);
    std::string line, out;
    bool dropped = false;
    while (std::getline(in, line)) {
      if (line.find(what) != std::string::npos) {
        dropped = true;
        continue;
      }
      out += line + "\n";
    }
    if (!dropped) throw std::logic_error("drop: '" + what + "' is not in " + p.file);
    text = out;
  }
  if (m["duplicate_first_key"] && m["duplicate_first_key"].as<bool>()) {
    // The first top-level `key: value` line, again right after itself.
    std::stringstream in(text);
    std::string line, out;
    bool done = false;
    while (std::getline(in, line)) {
      out += line + "\n";
      if (!done && !line.empty() && std::isalpha(static_cast<unsigned char>(line[0])) &&
          line.find(':') != std::string::npos) {
        out += line + "\n";
        done = true;
      }
    }
    if (!done) throw std::logic_error("duplicate_first_key: no top-level key in " + p.file);
    text = out;
  }
  if (m["nested"]) {
    const YAML::Node& n = m["nested"];
    const std::string after = n[0].as<std::string>();
    const std::size_t at = text.find(after);
    if (at == std::string::npos) throw std::logic_error("nested: '" + after + "' is not in " + p.file);
    std::string nest;
    const std::size_t depth = n[3].as<std::size_t>();
    for (std::size_t d = 0; d < depth; ++d) nest += n[1].as<std::string>();
    for (std::size_t d = 0; d < depth; ++d) nest += n[2].as<std::string>();
    text.insert(at + after.size(), nest);
  }
  if (m["prepend"]) text = Expand(m["prepend"].as<std::string>(), vars) + text;
  if (m["append"]) text += Expand(m["append"].as<std::string>(), vars);
  if (m["garbage"]) text += Garbage(m["garbage"].as<std::size_t>());
  if (m["truncate"]) text = text.substr(0, std::min(text.size(), m["truncate"].as<std::size_t>()));
  if (m["pad_mb"]) {  // a comment block that makes the file this large
    const std::size_t bytes = m["pad_mb"].as<std::size_t>() << 20;
    std::string line = "# " + std::string(76, 'x') + "\n";
    text.reserve(text.size() + bytes);
    while (text.size() < bytes) text += line;
  }
  return text;
}

enum class Verdict { kClear, kCorrectAccept, kVague, kWrongRefusal, kSilent, kHang, kCrash };
const char* Name(Verdict v) {
  switch (v) {
    case Verdict::kClear: return "refused clearly";
    case Verdict::kCorrectAccept: return "accepted correctly";
    case Verdict::kVague: return "vague";
    case Verdict::kWrongRefusal: return "refused a valid input";
    case Verdict::kSilent: return "SILENT ACCEPT";
    case Verdict::kHang: return "HANG";
    case Verdict::kCrash: return "CRASH";
  }
  return "?";
}

struct Judged {
  Verdict verdict;
  Outcome outcome;
  std::vector<std::string> missing;  // expected substrings not in the message
};

Judged RunProbe(const Probe& p, int index, const DataCopy& data) {
  const std::string out = data.Path("out/" + std::to_string(index));
  const std::string outfile = data.Path("out/" + std::to_string(index) + ".file");
  WriteText(outfile, "a file where a folder is expected\n");
  const std::string path = p.file.empty() ? "" : data.Path(p.file);
  std::map<std::string, std::string> vars{{"{v}", p.value},        {"{data}", data.root()},
                                          {"{models}", data.Path("models")}, {"{out}", out},
                                          {"{outfile}", outfile},   {"{file}", path}};
  std::string original;
  bool existed = false;
  if (!path.empty()) {
    existed = fs::exists(path);
    if (existed) original = ReadText(path);
    const std::optional<std::string> text = Mutate(p, original, vars);
    if (text) WriteText(path, *text);
    else fs::remove(path);
  }
  std::vector<std::string> args;
  for (const std::string& a : p.args) args.push_back(Expand(a, vars));
  constexpr std::size_t kMemory = std::size_t{3} << 30;
  Judged j{Verdict::kCrash, {}, {}};
  if (!p.loader.empty())
    j.outcome = RunIsolated(
        [&] {
          for (const auto& [k, v] : data.Env()) setenv(k.c_str(), v.c_str(), 1);
          Load(p.loader, path, data);
        },
        p.timeout, kMemory);
  else
    j.outcome = RunProgram(S4C_S4C_BINARY, args, data.Env(), p.timeout, kMemory);
  if (!path.empty()) {
    if (existed) WriteText(path, original);
    else fs::remove(path);
  }
  std::vector<std::string> expect;
  for (const std::string& e : p.expect) expect.push_back(Expand(e, vars));
  // A refusal of a file names it: its name at least (the loaders print the path as resolved).
  if (!path.empty() && !p.accept) expect.push_back(p.names.empty() ? fs::path(path).filename().string() : p.names);
  for (const std::string& e : expect)
    if (j.outcome.message.find(e) == std::string::npos) j.missing.push_back(e);
  switch (j.outcome.result) {
    case Result::kHang: j.verdict = Verdict::kHang; break;
    case Result::kCrash: j.verdict = Verdict::kCrash; break;
    case Result::kForeign: j.verdict = p.accept ? Verdict::kWrongRefusal : Verdict::kVague; break;
    // An accept probe's expect is what the output must show it did (a joint locked as asked):
    // accepted without it is a silent mistake.
    case Result::kAccepted: j.verdict = p.accept && j.missing.empty() ? Verdict::kCorrectAccept : Verdict::kSilent; break;
    case Result::kRefused:
      j.verdict = p.accept ? Verdict::kWrongRefusal : j.missing.empty() ? Verdict::kClear : Verdict::kVague;
      break;
  }
  return j;
}

bool Good(Verdict v) { return v == Verdict::kClear || v == Verdict::kCorrectAccept; }

std::string OneLine(std::string s, std::size_t max = 220) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s.size() > max ? s.substr(0, max) + "..." : s;
}

struct Row {
  int tried = 0;
  std::map<Verdict, int> count;
};

void PrintTable(const std::string& title, const std::map<std::string, Row>& rows) {
  std::printf("\n%s\n", title.c_str());
  std::printf("%-10s %6s %9s %9s %6s %9s %7s %5s %6s\n", "kind", "tried", "refused", "accepted", "vague",
              "wrong-ref", "silent", "hang", "crash");
  std::printf("%-10s %6s %9s %9s %6s %9s %7s %5s %6s\n", "", "", "clearly", "correctly", "", "", "accept", "", "");
  Row total;
  for (const auto& [kind, r] : rows) {
    auto c = [&](Verdict v) { return r.count.count(v) ? r.count.at(v) : 0; };
    std::printf("%-10s %6d %9d %9d %6d %9d %7d %5d %6d\n", kind.c_str(), r.tried, c(Verdict::kClear),
                c(Verdict::kCorrectAccept), c(Verdict::kVague), c(Verdict::kWrongRefusal), c(Verdict::kSilent),
                c(Verdict::kHang), c(Verdict::kCrash));
    total.tried += r.tried;
    for (const auto& [v, n] : r.count) total.count[v] += n;
  }
  auto c = [&](Verdict v) { return total.count.count(v) ? total.count.at(v) : 0; };
  std::printf("%-10s %6d %9d %9d %6d %9d %7d %5d %6d\n", "total", total.tried, c(Verdict::kClear),
              c(Verdict::kCorrectAccept), c(Verdict::kVague), c(Verdict::kWrongRefusal), c(Verdict::kSilent),
              c(Verdict::kHang), c(Verdict::kCrash));
}

// Runs the probes `want` selects; prints the bad ones (all with `verbose`) and returns them.
std::vector<std::string> RunAll(const ProbeSet& set, const std::function<bool(const Probe&)>& want, bool verbose,
                                std::map<std::string, Row>* active, std::map<std::string, Row>* pending,
                                std::vector<std::string>* accepts) {
  DataCopy data(S4C_MODELS_DIR);
  std::vector<std::string> bad;
  for (std::size_t i = 0; i < set.probes.size(); ++i) {
    const Probe& p = set.probes[i];
    if (!want(p)) continue;
    const bool is_pending = !p.needs.empty() && set.pending.count(p.needs);
    const Judged j = RunProbe(p, static_cast<int>(i), data);
    Row& row = (is_pending ? *pending : *active)[p.kind];
    ++row.tried;
    ++row.count[j.verdict];
    const std::string label = p.kind + " / " + p.name + (p.file.empty() ? "" : " (" + p.file + ")") +
                              (is_pending ? " [pending: " + p.needs + "]" : "");
    if (j.verdict == Verdict::kCorrectAccept && accepts) accepts->push_back(label + (p.why.empty() ? "" : ": " + p.why));
    if (!Good(j.verdict) || verbose) {
      std::string line = std::string(Name(j.verdict)) + ": " + label + "\n    -> " + Name(j.outcome.result);
      if (j.outcome.signal) line += " (signal " + std::to_string(j.outcome.signal) + ")";
      line += " after " + std::to_string(j.outcome.seconds).substr(0, 5) + " s: " + OneLine(j.outcome.message);
      if (!j.missing.empty()) {
        line += "\n    missing:";
        for (const std::string& m : j.missing) line += " '" + m + "'";
      }
      if (!is_pending && !Good(j.verdict)) bad.push_back(line);
      std::printf("%s\n", line.c_str());
    }
  }
  return bad;
}

TEST(BadInput, TheProbesApplyToTheShippedFiles) {
  // A probe whose text no longer matches its file would test nothing: every mutation applies,
  // pending ones included, and the suite keeps at least the 321 inputs' worth of kinds.
  const ProbeSet set = ReadProbes();
  DataCopy data(S4C_MODELS_DIR);
  std::set<std::string> kinds;
  for (const Probe& p : set.probes) {
    kinds.insert(p.kind);
    EXPECT_TRUE(p.loader.empty() || std::count(LoaderNames().begin(), LoaderNames().end(), p.loader))
        << p.name << ": loader " << p.loader;
    EXPECT_TRUE(!p.loader.empty() || !p.args.empty()) << p.name << ": neither a loader nor a command line";
    EXPECT_TRUE(p.accept || !p.expect.empty() || !p.file.empty()) << p.name << ": a refusal without expected text";
    if (p.file.empty()) continue;
    EXPECT_TRUE(fs::exists(data.Path(p.file)) || p.mutation["text"]) << p.name << ": no file " << p.file;
    const std::string original = fs::exists(data.Path(p.file)) ? ReadText(data.Path(p.file)) : "";
    EXPECT_NO_THROW(Mutate(p, original, {{"{v}", p.value}})) << p.kind << " / " << p.name;
  }
  EXPECT_GE(set.probes.size(), 321u);
  for (const char* k : {"urdf", "arm", "scenario", "door", "plant", "scene", "params", "cli", "output", "deploy", "relay"})
    EXPECT_TRUE(kinds.count(k)) << "no probe of kind " << k;
}

// One test per kind, so that ctest runs kinds side by side.
class BadInputKind : public ::testing::TestWithParam<const char*> {};

TEST_P(BadInputKind, EveryProbeOfAFinishedAreaIsRefusedClearly) {
  const ProbeSet set = ReadProbes();
  const std::string kind = GetParam();
  std::map<std::string, Row> active, pending;
  const std::vector<std::string> bad = RunAll(
      set, [&](const Probe& p) { return p.kind == kind && (p.needs.empty() || !set.pending.count(p.needs)); }, false,
      &active, &pending, nullptr);
  PrintTable("bad-input probes of kind " + kind + " (areas pending on other branches skipped)", active);
  EXPECT_GT(active[kind].tried, 0);
  for (const std::string& b : bad) ADD_FAILURE() << b;
}

INSTANTIATE_TEST_SUITE_P(Kinds, BadInputKind,
                         ::testing::Values("urdf", "arm", "plant", "scene", "scenario", "door", "params", "deploy", "relay",
                                           "cli", "output"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

int Table(int argc, char** argv) {
  std::string kind, name;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--kind" && i + 1 < argc) kind = argv[++i];
    else if (a == "--name" && i + 1 < argc) name = argv[++i];
    else if (a == "--verbose") verbose = true;
  }
  const ProbeSet set = ReadProbes();
  std::map<std::string, Row> active, pending;
  std::vector<std::string> accepts;
  const auto bad = RunAll(
      set, [&](const Probe& p) { return (kind.empty() || p.kind == kind) && p.name.find(name) != std::string::npos; },
      verbose, &active, &pending, &accepts);
  PrintTable("bad-input probes: finished areas", active);
  std::string areas;
  for (const std::string& a : set.pending) areas += (areas.empty() ? "" : ", ") + a;
  PrintTable("bad-input probes: pending areas (" + areas + ")", pending);
  std::printf("\nvalid-but-unusual inputs that load (accepted correctly):\n");
  for (const std::string& a : accepts) std::printf("  %s\n", a.c_str());
  return bad.empty() ? 0 : 1;
}

}  // namespace
}  // namespace s4c::testing::bad_input

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--table") return s4c::testing::bad_input::Table(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
