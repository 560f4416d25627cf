#pragma once
// The YAML archive: reads the configuration structs that declare their fields with a Serialize
// member (controller/serialize.h), and lists the keys they declare. One reader for every file
// kind (arm, plant, scene, scenario and identified-parameter files). Configure time only.
//
// Reading. A document is one or more layers of the same file kind, earliest first: a scenario
// file with `base: other.yaml` is [other.yaml, the file]. Layers merge key by key: a mapping
// (a struct) merges with the same mapping of the layers below it, key by key, at every depth; a
// scalar or a list replaces what is below it. So a variant states only what differs, down to one
// key of a block (`controller: {force_gain: 0.3}` keeps the base's gains and estimator).
// Every field remembers the file, line and key path it was read from (its Origin), so that the
// loader can run the struct's own Validate and name the place of a bad value.
//
// Refusals, each ConfigError "<file>:<line>: <key path>: ...":
//   - a key the struct does not declare: "unknown key; allowed: a, b, c" (and "did you mean b?"
//     for a near miss);
//   - a key given twice in one mapping: "duplicate key (first on line N)" (yaml-cpp 0.7 keeps
//     both entries, so the reader sees them);
//   - a value of the wrong type: "expected a number, found 'abc'", "expected a list of numbers,
//     found a mapping", "expected one of other, own; found 'ohter'", "expected 3 values, found 2";
//   - a required key that no layer states: "missing".
// Sizes that depend on the model (one value per joint) are checked by the struct's Validate.

#include <s4c/controller/serialize.h>

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace s4c::yaml {

/// Where a field's value came from. line 0: no file stated it (the default, or set by code).
struct Origin {
  std::string file;
  int line = 0;
  std::string path;  ///< key path in the document, e.g. "controller.gains.kp"
};
/// Field address -> origin, filled while reading.
using Origins = std::map<const void*, Origin>;

/// One mapping of a document and the file it came from.
struct Layer {
  YAML::Node node;                      ///< a mapping, or null (an empty one)
  std::string file;
  std::string path;                     ///< key path of `node` in the document ("" at the top)
  std::vector<std::string> extra_keys;  ///< keys allowed here besides the declared ones ("base")
};

/// "file:line: path" (":line" only when known).
struct Where {
  std::string file;
  int line = 0;
  std::string path;
  std::string Text() const;
};

namespace detail {
template <class T, class A, class = void>
struct HasSerialize : std::false_type {};
template <class T, class A>
struct HasSerialize<T, A, std::void_t<decltype(std::declval<T&>().Serialize(std::declval<A*>()))>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T, class Alloc>
struct IsVector<std::vector<T, Alloc>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// "a.b" ("b" when `path` is empty).
std::string Join(const std::string& path, const std::string& key);
/// How a value looks, for "found ...": 'text', a list, a mapping, nothing.
std::string Describe(const YAML::Node& n);
int Line(const YAML::Node& n);
long double Whole(const YAML::Node& n, const Where& w, long double min, long double max);
}  // namespace detail

/// The closest of `candidates` to `word` if it is a near miss (a typo: at most one edit in
/// three letters, a swap of neighbours counting as one), else "".
std::string NearMiss(const std::string& word, const std::vector<std::string>& candidates);

// Leaf values. Each throws ConfigError "<where>: expected ..., found ...".
void ReadValue(const YAML::Node& n, const Where& w, double* v);  ///< a finite number
void ReadValue(const YAML::Node& n, const Where& w, bool* v);
void ReadValue(const YAML::Node& n, const Where& w, std::string* v);
void ReadValue(const YAML::Node& n, const Where& w, std::map<std::string, double>* v);  ///< name: number

/// A whole number within the type's range.
template <class I, std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>, int> = 0>
void ReadValue(const YAML::Node& n, const Where& w, I* v) {
  *v = static_cast<I>(detail::Whole(n, w, static_cast<long double>(std::numeric_limits<I>::min()),
                                    static_cast<long double>(std::numeric_limits<I>::max())));
}

/// A name of the enum (NamesOf(E)).
template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
void ReadValue(const YAML::Node& n, const Where& w, E* v) {
  if (!n.IsScalar() || !TryParseEnum(n.Scalar(), v))
    throw ConfigError(w.Text() + ": expected one of " + EnumNameList<E>() + "; found " + detail::Describe(n));
}

/// A list of numbers: exactly R of them for a fixed size, at most MR for a bounded one.
template <int R, int O, int MR>
void ReadValue(const YAML::Node& n, const Where& w, Eigen::Matrix<double, R, 1, O, MR, 1>* v) {
  if (!n.IsSequence()) throw ConfigError(w.Text() + ": expected a list of numbers, found " + detail::Describe(n));
  const int size = static_cast<int>(n.size());
  if (R != Eigen::Dynamic && size != R)
    throw ConfigError(w.Text() + ": expected " + std::to_string(R) + " values, found " + std::to_string(size));
  if (MR != Eigen::Dynamic && size > MR)
    throw ConfigError(w.Text() + ": expected at most " + std::to_string(MR) + " values, found " + std::to_string(size));
  v->resize(size);
  for (int i = 0; i < size; ++i)
    ReadValue(n[i], Where{w.file, detail::Line(n[i]), w.path + "[" + std::to_string(i) + "]"}, &(*v)(i));
}

/// Reads the layers of one mapping into a struct: the archive a Serialize member is called with.
class Reader {
 public:
  /// `path` is the mapping's key path, `file` the file to name when no layer holds it.
  Reader(std::vector<Layer> layers, Origins* origins, std::string path, std::string file);

  /// Reads `key` into *value if a layer states it (the last one that does); a struct (a
  /// mapping) merges over all layers. kRequired: refused as missing when none states it.
  template <class T>
  void Visit(const char* key, T* value, Presence presence = kOptional) {
    declared_.emplace_back(key);
    if constexpr (detail::HasSerialize<T, Reader>::value) {
      VisitMapping(key, presence, {}, [value](Reader* r) { value->Serialize(r); });
    } else if constexpr (detail::IsOptional<T>::value) {
      if (!Has(key)) {
        if (presence == kRequired) Missing(key);
        return;
      }
      if (!value->has_value()) value->emplace();
      declared_.pop_back();
      Visit(key, &**value, presence);
    } else {
      const Found f = Find(key);
      if (!f.layer) {
        origins_->emplace(static_cast<const void*>(value), Origin{file_, 0, detail::Join(path_, key)});
        if (presence == kRequired) Missing(key);
        return;
      }
      const Where w{f.layer->file, f.line, detail::Join(f.layer->path, key)};
      (*origins_)[static_cast<const void*>(value)] = Origin{w.file, w.line, w.path};
      ReadNode(f.value, w, value);
    }
  }

  /// A mapping whose fields `body(Reader*)` visits (fields of several structs in one block).
  template <class F>
  void VisitBlock(const char* key, F&& body, Presence presence = kOptional) {
    declared_.emplace_back(key);
    VisitMapping(key, presence, {}, [&body](Reader* r) { body(r); });
  }

  /// The mapping `key` read into each of `values`; inside it, `key.<names[i]>` (optional)
  /// overrides fields for values[i] only. Every value gets the shared keys of all layers first,
  /// then its own overrides of all layers.
  template <class T>
  void VisitShared(const char* key, std::initializer_list<const char*> names, std::initializer_list<T*> values) {
    declared_.emplace_back(key);
    const std::vector<std::string> extra(names.begin(), names.end());
    const std::vector<Layer> shared = SubLayers(key, extra);
    auto name = names.begin();
    for (T* value : values) {
      std::vector<Layer> layers = shared;
      for (const Layer& s : shared) {
        const Found f = Find(s, *name);
        if (f.layer) layers.push_back(MappingLayer(f, s, *name, {}));
      }
      Reader child(std::move(layers), origins_, detail::Join(path_, key), file_);
      value->Serialize(&child);
      child.Finish();
      ++name;
    }
  }

  /// A key the file may hold that nothing reads (e.g. provenance written for people).
  void Skip(const char* key) { declared_.emplace_back(key); }

  /// Refuses the first unknown or duplicate key of the layers (in file order), then the first
  /// missing required one.
  void Finish() const;

 private:
  struct Found {
    const Layer* layer = nullptr;
    YAML::Node value;
    int line = 0;
  };
  static Found Find(const Layer& layer, const std::string& key);
  Found Find(const std::string& key) const;  // the last layer stating `key`
  bool Has(const std::string& key) const { return Find(key).layer != nullptr; }
  void Missing(const std::string& key);
  static Layer MappingLayer(const Found& f, const Layer& in, const std::string& key, std::vector<std::string> extra);
  std::vector<Layer> SubLayers(const std::string& key, const std::vector<std::string>& extra) const;

  template <class F>
  void VisitMapping(const char* key, Presence presence, const std::vector<std::string>& extra, F&& serialize) {
    std::vector<Layer> sub = SubLayers(key, extra);
    const bool absent = sub.empty();
    if (absent && presence == kRequired) {
      Missing(key);
      return;
    }
    const std::string file = absent ? file_ : sub.back().file;
    Reader child(std::move(sub), origins_, detail::Join(path_, key), file);
    child.absent_ = absent;  // defaults only: nothing inside is missing
    serialize(&child);
    child.Finish();
  }

  // A value of any declared type: structs and lists of structs recurse.
  template <class T>
  void ReadNode(const YAML::Node& n, const Where& w, T* value) {
    if constexpr (detail::HasSerialize<T, Reader>::value) {
      if (!n.IsMap() && !n.IsNull()) throw ConfigError(w.Text() + ": expected a mapping, found " + detail::Describe(n));
      Reader child({Layer{n, w.file, w.path, {}}}, origins_, w.path, w.file);
      value->Serialize(&child);
      child.Finish();
    } else if constexpr (detail::IsVector<T>::value) {
      if (!n.IsSequence()) throw ConfigError(w.Text() + ": expected a list, found " + detail::Describe(n));
      value->clear();
      value->resize(n.size());  // lists replace; elements are read in place (their origins stay put)
      for (size_t i = 0; i < n.size(); ++i)
        ReadNode(n[i], Where{w.file, detail::Line(n[i]), w.path + "[" + std::to_string(i) + "]"}, &(*value)[i]);
    } else {
      ReadValue(n, w, value);
    }
  }

  std::vector<Layer> layers_;
  Origins* origins_;
  std::string path_, file_;
  std::vector<std::string> declared_;
  std::string missing_;  // the first missing required key, refused by Finish
  bool absent_ = false;
};

/// Lists the keys a struct declares, as key paths ("controller.gains.kp"; the first entry of a
/// list of structs as "operator.waypoints[0].name"). For tests and documentation.
class KeyLister {
 public:
  KeyLister(std::vector<std::string>* keys, std::string path) : keys_(keys), path_(std::move(path)) {}

  template <class T>
  void Visit(const char* key, T* value, Presence = kOptional) {
    const std::string path = detail::Join(path_, key);
    keys_->push_back(path);
    ListInside(path, value);
  }
  template <class F>
  void VisitBlock(const char* key, F&& body, Presence = kOptional) {
    const std::string path = detail::Join(path_, key);
    keys_->push_back(path);
    KeyLister inside(keys_, path);
    body(&inside);
  }
  template <class T>
  void VisitShared(const char* key, std::initializer_list<const char*> names, std::initializer_list<T*> values) {
    const std::string path = detail::Join(path_, key);
    keys_->push_back(path);
    T shared = **values.begin();
    ListInside(path, &shared);
    auto value = values.begin();
    for (const char* name : names) {
      keys_->push_back(detail::Join(path, name));
      T own = **value++;
      ListInside(detail::Join(path, name), &own);
    }
  }
  void Skip(const char* key) { keys_->push_back(detail::Join(path_, key)); }

 private:
  template <class T>
  void ListInside(const std::string& path, T* value) {
    if constexpr (detail::HasSerialize<T, KeyLister>::value) {
      KeyLister inside(keys_, path);
      value->Serialize(&inside);
    } else if constexpr (detail::IsOptional<T>::value) {
      typename T::value_type v = value->has_value() ? **value : typename T::value_type{};
      ListInside(path, &v);
    } else if constexpr (detail::IsVector<T>::value) {
      using E = typename T::value_type;
      if constexpr (detail::HasSerialize<E, KeyLister>::value) {
        E first = value->empty() ? E{} : value->front();
        ListInside(path + "[0]", &first);
      }
    }
  }
  std::vector<std::string>* keys_;
  std::string path_;
};

/// Every key path `value` declares (its Serialize, with the values it holds now: a struct whose
/// keys depend on a field, such as an experiment's kind, lists those of that value).
template <class T>
std::vector<std::string> DeclaredKeys(T value) {
  std::vector<std::string> keys;
  KeyLister lister(&keys, "");
  value.Serialize(&lister);
  return keys;
}

/// A YAML document to read into a struct, and the origins of what it set.
class Document {
 public:
  /// Reads `file`, a mapping: ConfigError "<file>: file not found", "<file>: cannot read the
  /// <what>", "<file>:<line>: not valid YAML: ..." or "<file>: expected a mapping at the top
  /// level". With `allow_base`, `base: other.yaml` (relative to the file's folder) makes
  /// other.yaml the layer below the file; a base file cannot have a base itself.
  static Document Open(const std::string& file, const std::string& what = "file", bool allow_base = false);
  /// One mapping of `file` at key path `path` (e.g. one arm's block of a plant file).
  Document(YAML::Node node, std::string file, std::string path = "");

  /// Reads the document into *value (its Serialize); what the document does not state keeps
  /// its value. Throws ConfigError (see the top of this header).
  template <class T>
  void Read(T* value) {
    Reader reader(layers_, &origins_, path_, file_);
    value->Serialize(&reader);
    reader.Finish();
  }

  /// Runs `validate` (the struct's own Validate) and rethrows its ConfigError with the file,
  /// line and key path of the field a FieldError names ("<file>:<line>: controller.force_gain:
  /// expected Cf in 0..1, found 1.5"); any other ConfigError gets the file in front.
  template <class F>
  void Validate(F&& validate) const {
    try {
      validate();
    } catch (const ConfigError& e) {
      throw ConfigError(Locate(e));
    }
  }
  /// The message Validate throws for `e`.
  std::string Locate(const ConfigError& e) const;
  /// Where the field at `field` was read from, or null if this document did not visit it.
  const Origin* Find(const void* field) const;

  const std::string& file() const noexcept { return file_; }
  const std::vector<Layer>& layers() const noexcept { return layers_; }

 private:
  Document() = default;
  std::vector<Layer> layers_;
  std::string file_, path_;
  Origins origins_;
};

}  // namespace s4c::yaml
