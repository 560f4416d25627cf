// Fuzz of the YAML (and URDF) loaders: random mutations of the shipped files in models/ and
// scenarios/ fed to the loader that reads each (tests/bad_input/harness.h), each case in a child
// process under a time bound. A case fails on
//   - a crash (a signal, or a sanitizer's report) or a hang (past the time bound);
//   - an exception that is not s4c::Error escaping a loader (raw yaml-cpp, std::bad_alloc, ...);
//   - a silent accept: the mutated file loads although the mutation put a value outside every
//     field's domain: a number made non-finite (NaN, +-Inf, 1e999), a number replaced by a word,
//     a list or a mapping, a key given twice in one mapping, or a key misspelled (outside the
//     free-form maps whose keys are names: locked_joints). These the archive refuses by its
//     rules (controller/io/archive.h), so an accept is a loader reading around it.
// Other mutations (deleting a line, -0, 1e308, huge integers, truncation, binary bytes, deep
// nesting) may load or be refused; they must only not crash, hang or throw a foreign error.
//
//   yaml_fuzz_test                         the default: a fixed number of cases, fixed seed
//   yaml_fuzz_test --cases N --seed S      a longer run (--verbose prints every case,
//                                          --max-depth D nests up to D levels; default 5000)

#include "tests/bad_input/harness.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <regex>

namespace s4c::testing::bad_input {
namespace {

int g_cases = 150;
unsigned g_seed = 1;
bool g_verbose = false;
// Deepest nesting tried. urdfdom's XML parsing takes super-linear time in the depth (measured
// with `s4c model info` on leader.urdf: 6000 levels 1.0 s, 12000 4.7 s, 18237 16.7 s), an open
// finding listed below; beyond a few thousand levels a case would only measure that again.
std::size_t g_max_depth = 5000;

const std::vector<std::string>& ShippedFiles() {
  static const std::vector<std::string> files = [] {
    std::vector<std::string> out;
    const fs::path models(S4C_MODELS_DIR);
    for (const char* dir : {"wam", "scenes", "ident", "deploy"})
      for (const auto& e : fs::directory_iterator(models / dir)) {
        const std::string ext = e.path().extension().string();
        const std::string name = e.path().filename().string();
        // A *_barrett.yaml deployment names libbarrett's config in /etc/barrett, which only the
        // arms' computer has: it cannot load here unmutated.
        if (name.find("_barrett") != std::string::npos) continue;
        if (ext == ".yaml" || ext == ".urdf") out.push_back(std::string("models/") + dir + "/" + name);
      }
    for (const auto& e : fs::directory_iterator(models.parent_path() / "scenarios"))
      if (e.path().extension() == ".yaml") out.push_back("scenarios/" + e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }();
  return files;
}

enum class Kind {
  kNonFinite, kWrongType, kDuplicate, kTypo,  // must be refused
  kDelete, kExtreme, kTruncate, kBinary, kDeep, kSwapLines  // must only be handled
};
const char* Name(Kind k) {
  switch (k) {
    case Kind::kNonFinite: return "non-finite number";
    case Kind::kWrongType: return "wrong type";
    case Kind::kDuplicate: return "duplicate key";
    case Kind::kTypo: return "misspelled key";
    case Kind::kDelete: return "deleted line";
    case Kind::kExtreme: return "extreme number";
    case Kind::kTruncate: return "truncation";
    case Kind::kBinary: return "binary bytes";
    case Kind::kDeep: return "deep nesting";
    case Kind::kSwapLines: return "swapped lines";
  }
  return "?";
}
bool MustRefuse(Kind k) { return k == Kind::kNonFinite || k == Kind::kWrongType || k == Kind::kDuplicate || k == Kind::kTypo; }

// Silent accepts found by this fuzz in loaders that no part of issue 12 had changed, reported as
// open findings (printed, not failed) until fixed. None is left: the paper's claims file, read
// without the archive, now refuses a key given twice, a misspelled key and a wrong-typed or
// non-number setting (scenarios/claims.cc). Kept so that a new one can be listed here.
bool OpenFinding(const std::string& /*loader*/, Kind /*k*/) { return false; }

struct Mutation {
  Kind kind;
  std::string text;
  std::string what;      // for the report: the line before and after
  std::string top_key;   // the top-level key whose block holds the mutated line ("" if none)
};

// The top-level key whose block holds line i (the nearest unindented `key:` at or above it).
std::string TopKey(const std::vector<std::string>& lines, std::size_t i) {
  static const std::regex key(R"(^([A-Za-z_][A-Za-z0-9_]*):)");
  for (std::size_t j = i + 1; j-- > 0;) {
    std::smatch m;
    if (std::regex_search(lines[j], m, key)) return m[1];
  }
  return "";
}

// Keys a loader declares as written for people and never read (the archive's Skip): a change
// under them changes no configuration, so the refusal oracles do not apply there. Identified-
// parameter files: controller/io/parameter_file.h.
bool Provenance(const std::string& loader, const std::string& top_key) {
  static const std::map<std::string, std::vector<std::string>> skipped{
      {"params", {"urdf", "parameter_frame", "data", "validation_nrmse_percent"}}};
  const auto it = skipped.find(loader);
  return it != skipped.end() && std::count(it->second.begin(), it->second.end(), top_key) > 0;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}
std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// The part of a YAML line before a comment (a '#' after a space or at the start).
std::size_t CodeEnd(const std::string& line) {
  for (std::size_t i = 0; i < line.size(); ++i)
    if (line[i] == '#' && (i == 0 || line[i - 1] == ' ')) return i;
  return line.size();
}

// Number tokens in the code part of a YAML line: [start, length] of values (after ':', '[', ','
// or '- '), not inside quotes, not a key.
std::vector<std::pair<std::size_t, std::size_t>> Numbers(const std::string& line) {
  static const std::regex number(R"((^|[:\[,{]\s*|^\s*-\s+)(-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?=\s*(?:[,\]}]|$)))");
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::string code = line.substr(0, CodeEnd(line));
  if (code.find('"') != std::string::npos || code.find('\'') != std::string::npos) return out;
  for (auto it = std::sregex_iterator(code.begin(), code.end(), number); it != std::sregex_iterator(); ++it)
    out.emplace_back(static_cast<std::size_t>(it->position(2)), static_cast<std::size_t>(it->length(2)));
  return out;
}

// Keys of a YAML line: `key:` at the start of the line (after indentation and "- "), or after
// '{' or ',' in a flow mapping.
std::vector<std::pair<std::size_t, std::size_t>> Keys(const std::string& line) {
  static const std::regex key(R"((^\s*(?:-\s+)?|[{,]\s*)([A-Za-z_][A-Za-z0-9_]*):(?=\s|$))");
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::string code = line.substr(0, CodeEnd(line));
  for (auto it = std::sregex_iterator(code.begin(), code.end(), key); it != std::sregex_iterator(); ++it)
    out.emplace_back(static_cast<std::size_t>(it->position(2)), static_cast<std::size_t>(it->length(2)));
  return out;
}

// Keys that are data, not field names: a misspelling there is another valid name (or refused
// later, by the model, as an unknown joint), so the typo oracle does not apply.
bool FreeFormLine(const std::vector<std::string>& lines, std::size_t i) {
  if (lines[i].find("locked_joints") != std::string::npos) return true;
  // A line inside a block whose header is a free-form key.
  const std::size_t indent = lines[i].find_first_not_of(' ');
  for (std::size_t j = i; j-- > 0;) {
    const std::size_t ind = lines[j].find_first_not_of(' ');
    if (ind == std::string::npos || ind >= indent) continue;
    return lines[j].find("locked_joints") != std::string::npos;
  }
  return false;
}

template <class Rng>
std::size_t Pick(Rng& rng, std::size_t n) {
  return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

// One mutation of `text` (a YAML file; a URDF gets the kinds that make sense for XML).
template <class Rng>
std::optional<Mutation> Mutate(const std::string& text, bool xml, Rng& rng) {
  std::vector<std::string> lines = Lines(text);
  if (lines.empty()) return std::nullopt;
  const int kind = static_cast<int>(Pick(rng, 10));
  auto with = [&](std::size_t i, const std::string& line, Kind k) {
    Mutation m{k, "", lines[i] + "  ->  " + line, TopKey(lines, i)};
    lines[i] = line;
    m.text = Join(lines);
    return m;
  };
  switch (kind) {
    case 0:
    case 1:
    case 2: {  // a number: non-finite, a word/list/mapping, or an extreme that is still a number
      std::vector<std::size_t> with_numbers;
      for (std::size_t i = 0; i < lines.size(); ++i)
        if (!xml && !Numbers(lines[i]).empty()) with_numbers.push_back(i);
      if (xml) {  // a numeric attribute of the URDF
        static const std::regex attr(R"re(="(-?[0-9.eE+-]+)")re");
        for (std::size_t i = 0; i < lines.size(); ++i)
          if (std::regex_search(lines[i], attr)) with_numbers.push_back(i);
        if (with_numbers.empty()) return std::nullopt;
        const std::size_t i = with_numbers[Pick(rng, with_numbers.size())];
        static const char* kValues[] = {"nan", "inf", "-inf", "1e308", "-0", "abc", "", "1e999"};
        const std::string v = kValues[Pick(rng, 8)];
        std::smatch m;
        std::regex_search(lines[i], m, attr);
        std::string line = lines[i];
        line.replace(static_cast<std::size_t>(m.position(1)), static_cast<std::size_t>(m.length(1)), v);
        return with(i, line, Kind::kExtreme);  // URDF: no oracle beyond no crash (urdfdom's rules)
      }
      if (with_numbers.empty()) return std::nullopt;
      const std::size_t i = with_numbers[Pick(rng, with_numbers.size())];
      const auto numbers = Numbers(lines[i]);
      const auto [at, len] = numbers[Pick(rng, numbers.size())];
      static const char* kNonFinite[] = {".nan", ".inf", "-.inf", ".NaN", "1e999", "-1e999"};
      static const char* kWrongType[] = {"abc", "[1, 2]", "{a: 1}", "true", "\"\"", "~", "0x", "1.2.3"};
      static const char* kExtreme[] = {"1e308", "-1e308", "-0", "-0.0", "99999999999999999999999", "-9223372036854775809",
                                       "4294967296", "1e-320", "0"};
      std::string v;
      Kind k;
      if (kind == 0) v = kNonFinite[Pick(rng, 6)], k = Kind::kNonFinite;
      else if (kind == 1) v = kWrongType[Pick(rng, 8)], k = Kind::kWrongType;
      else v = kExtreme[Pick(rng, 9)], k = Kind::kExtreme;
      std::string line = lines[i];
      line.replace(at, len, v);
      return with(i, line, k);
    }
    case 3: {  // a key given twice (the same line again)
      if (xml) return std::nullopt;
      std::vector<std::size_t> keyed;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const auto keys = Keys(lines[i]);
        // A list item's first key ("- name: x") would start a new item, not repeat a key.
        if (!keys.empty() && lines[i].find("- ") != lines[i].find_first_not_of(' ')) keyed.push_back(i);
      }
      if (keyed.empty()) return std::nullopt;
      const std::size_t i = keyed[Pick(rng, keyed.size())];
      // Only a key whose value is on its line: a block header repeated would take no children.
      const std::string code = lines[i].substr(0, CodeEnd(lines[i]));
      if (code.find_last_not_of(' ') == code.find(':')) return std::nullopt;
      Mutation m{Kind::kDuplicate, "", "line " + std::to_string(i + 1) + " twice: " + lines[i], TopKey(lines, i)};
      lines.insert(lines.begin() + static_cast<long>(i) + 1, lines[i]);
      m.text = Join(lines);
      return m;
    }
    case 4: {  // a key misspelled
      if (xml) return std::nullopt;
      std::vector<std::size_t> keyed;
      for (std::size_t i = 0; i < lines.size(); ++i)
        if (!Keys(lines[i]).empty() && !FreeFormLine(lines, i)) keyed.push_back(i);
      if (keyed.empty()) return std::nullopt;
      const std::size_t i = keyed[Pick(rng, keyed.size())];
      const auto keys = Keys(lines[i]);
      const auto [at, len] = keys[Pick(rng, keys.size())];
      std::string line = lines[i];
      std::string key = line.substr(at, len);
      switch (Pick(rng, 3)) {
        case 0: key += "x"; break;
        case 1: key = key.size() > 1 ? key.substr(1) + "q" : key + "q"; break;
        default: key = "Z" + key; break;
      }
      line.replace(at, len, key);
      return with(i, line, Kind::kTypo);
    }
    case 5: {  // a line deleted
      const std::size_t i = Pick(rng, lines.size());
      Mutation m{Kind::kDelete, "", "deleted line " + std::to_string(i + 1) + ": " + lines[i], TopKey(lines, i)};
      lines.erase(lines.begin() + static_cast<long>(i));
      m.text = Join(lines);
      return m;
    }
    case 6: {  // truncated
      const std::size_t at = Pick(rng, text.size());
      return Mutation{Kind::kTruncate, text.substr(0, at), "truncated at byte " + std::to_string(at), ""};
    }
    case 7: {  // bytes that are not text
      std::string t = text;
      const std::size_t at = Pick(rng, t.size());
      std::string bytes;
      for (std::size_t n = 1 + Pick(rng, 16); n > 0; --n) bytes.push_back(static_cast<char>(Pick(rng, 256)));
      t.insert(at, bytes);
      return Mutation{Kind::kBinary, t, std::to_string(bytes.size()) + " bytes at " + std::to_string(at), ""};
    }
    case 8: {  // deep nesting in place of a value (flow lists or mappings, YAML) or elements (XML)
      const std::size_t depth = 100 + Pick(rng, g_max_depth - 99);
      const std::size_t i = Pick(rng, lines.size());
      std::string nest;
      if (xml) {
        for (std::size_t d = 0; d < depth; ++d) nest += "<a>";
        for (std::size_t d = 0; d < depth; ++d) nest += "</a>";
      } else {
        const bool map = Pick(rng, 2) == 0;
        for (std::size_t d = 0; d < depth; ++d) nest += map ? "{a: " : "[";
        nest += "1";
        for (std::size_t d = 0; d < depth; ++d) nest += map ? "}" : "]";
      }
      std::string line = lines[i];
      const std::size_t colon = xml ? std::string::npos : line.find(": ");
      line = colon == std::string::npos ? line + nest : line.substr(0, colon + 2) + nest;
      Mutation m = with(i, line, Kind::kDeep);
      m.what = "depth " + std::to_string(depth) + " at line " + std::to_string(i + 1);
      return m;
    }
    default: {  // two neighbouring lines swapped
      if (lines.size() < 2) return std::nullopt;
      const std::size_t i = Pick(rng, lines.size() - 1);
      std::swap(lines[i], lines[i + 1]);
      return Mutation{Kind::kSwapLines, Join(lines), "swapped lines " + std::to_string(i + 1) + ", " + std::to_string(i + 2), ""};
    }
  }
}

struct Tally {
  int cases = 0, refused = 0, accepted = 0;
  std::map<std::string, int> by_kind;
};

TEST(YamlFuzz, MutatedShippedFilesAreRefusedOrLoadNeverCrashOrHang) {
  DataCopy data(S4C_MODELS_DIR);
  for (const auto& [k, v] : data.Env()) setenv(k.c_str(), v.c_str(), 1);
  const std::vector<std::string>& files = ShippedFiles();
  ASSERT_GT(files.size(), 20u);
  // Each shipped file loads unmutated: otherwise every case of it would test the wrong thing.
  for (const std::string& f : files) {
    const std::string loader = LoaderFor(f);
    ASSERT_FALSE(loader.empty()) << f;
    const Outcome o = RunIsolated([&] { Load(loader, data.Path(f), data); }, 20, 0);
    ASSERT_EQ(o.result, Result::kAccepted) << f << ": " << o.message;
  }
  std::mt19937_64 rng(g_seed);
  std::map<std::string, int> results;  // "kind: result" -> count
  int cases = 0, failures = 0, open = 0;
  constexpr double kTimeBound = 10.0;  // s per case; the slowest loader takes well under 1 s
  while (cases < g_cases) {
    const std::string rel = files[Pick(rng, files.size())];
    const std::string path = data.Path(rel);
    const std::string original = ReadText(path);
    const bool xml = fs::path(rel).extension() == ".urdf";
    const std::optional<Mutation> m = Mutate(original, xml, rng);
    if (!m || m->text == original) continue;
    ++cases;
    WriteText(path, m->text);
    const std::string loader = LoaderFor(rel);
    const Outcome o = RunIsolated([&] { Load(loader, path, data); }, kTimeBound, std::size_t{3} << 30);
    WriteText(path, original);
    const bool provenance = Provenance(loader, m->top_key);
    ++results[std::string(Name(m->kind)) + (provenance ? " (provenance, not read)" : "") + ": " + Name(o.result)];
    std::string problem;
    if (o.result == Result::kCrash) problem = "crash (signal " + std::to_string(o.signal) + ")";
    else if (o.result == Result::kHang) problem = "hang (over " + std::to_string(kTimeBound) + " s)";
    else if (o.result == Result::kForeign) problem = "foreign exception";
    else if (o.result == Result::kAccepted && MustRefuse(m->kind) && !provenance) problem = "silent accept";
    if (!problem.empty() && problem == "silent accept" && OpenFinding(loader, m->kind)) {
      ++open;
      std::printf("fuzz: open finding: silent accept: %s (%s), %s: %s\n", rel.c_str(), loader.c_str(), Name(m->kind),
                  m->what.substr(0, 160).c_str());
    } else if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << problem << ": " << rel << " (" << loader << "), " << Name(m->kind) << ": " << m->what << "\n  "
                    << o.message.substr(0, 400) << "\n  (case " << cases << " of --seed " << g_seed << ")";
    } else if (g_verbose) {
      std::printf("ok %s %s: %s -> %s: %s\n", rel.c_str(), Name(m->kind), m->what.substr(0, 120).c_str(), Name(o.result),
                  o.message.substr(0, 160).c_str());
    }
  }
  std::printf("fuzz: %d cases of %zu shipped files, seed %u, %d failures, %d open findings\n", cases, files.size(), g_seed,
              failures, open);
  for (const auto& [k, n] : results) std::printf("fuzz:   %-40s %d\n", k.c_str(), n);
}

}  // namespace
}  // namespace s4c::testing::bad_input

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cases" && i + 1 < argc) s4c::testing::bad_input::g_cases = std::stoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) s4c::testing::bad_input::g_seed = static_cast<unsigned>(std::stoul(argv[++i]));
    else if (a == "--verbose") s4c::testing::bad_input::g_verbose = true;
    else if (a == "--max-depth" && i + 1 < argc) s4c::testing::bad_input::g_max_depth = std::max<std::size_t>(100, std::stoul(argv[++i]));
  }
  return RUN_ALL_TESTS();
}
