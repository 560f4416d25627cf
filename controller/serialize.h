#pragma once
// How a configuration struct declares its file fields: once, in a Serialize member (Drake's
// pattern), which an archive walks.
//
//   struct LinkConfig {
//     int delay_cycles = 0;
//     double loss = 0.0;
//     template <class Archive>
//     void Serialize(Archive* a) {
//       a->Visit("delay_cycles", &delay_cycles);  // [control periods]
//       a->Visit("loss", &loss);                  // probability, 0 <= loss < 1
//     }
//   };
//
// An archive offers
//   Visit(key, &field[, kRequired])  a value, a list, or a struct with its own Serialize (a
//                                    mapping in the file); kRequired: the file must state it,
//                                    otherwise the field keeps its default;
//   VisitBlock(key, body[, kRequired]) a mapping whose fields live in several structs: `body`
//                                    is called with the archive of the mapping;
//   VisitShared(key, {{"leader", &l}, {"follower", &f}}) one mapping read into every struct of
//                                    the list, with optional per-struct overrides inside it
//                                    (`key.leader`, `key.follower`);
//   Skip(key)                        a key the file may hold that nothing reads (provenance).
// The archives are s4c::yaml::Reader (reads YAML, refuses unknown keys; controller/io/archive.h)
// and s4c::yaml::KeyLister (lists the declared keys). Enums are visited by name: next to an enum
// E, `constexpr auto NamesOf(E)` returns its names (an array of EnumName<E>), found by ADL.
//
// Header-only and free of yaml-cpp, so that the structs declaring fields stay in s4c::core.
// Configure time only.

#include <s4c/controller/common.h>

#include <string>

namespace s4c {

/// Whether a file must state a field.
enum class Presence { kOptional, kRequired };
inline constexpr Presence kOptional = Presence::kOptional;
inline constexpr Presence kRequired = Presence::kRequired;

/// One name of an enum in files and on the command line.
template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// "a, b, c": every name of E.
template <class E>
std::string EnumNameList() {
  std::string s;
  for (const auto& n : NamesOf(E{})) s += (s.empty() ? "" : ", ") + std::string(n.name);
  return s;
}

/// The name of `value` ("unknown" if it has none). Real-time safe (returns a literal).
template <class E>
const char* EnumToString(E value) noexcept {
  for (const auto& n : NamesOf(E{}))
    if (n.value == value) return n.name;
  return "unknown";
}

/// The value called `name`; false if there is none.
template <class E>
bool TryParseEnum(const std::string& name, E* value) {
  for (const auto& n : NamesOf(E{}))
    if (name == n.name) {
      *value = n.value;
      return true;
    }
  return false;
}

}  // namespace s4c
