#include <s4c/controller/io/archive.h>

#include <s4c/controller/io/yaml_fields.h>

#include <algorithm>
#include <cmath>

namespace s4c::yaml {

std::string Where::Text() const {
  return file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + path;
}

namespace detail {

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string Describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

long double Whole(const YAML::Node& n, const Where& w, long double min, long double max) {
  const std::string expected = min >= 0 ? "expected a whole number >= 0" : "expected a whole number";
  if (!n.IsScalar()) throw ConfigError(w.Text() + ": " + expected + ", found " + Describe(n));
  long double v = 0;
  try {
    v = n.as<long double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(w.Text() + ": " + expected + ", found " + Describe(n));
  }
  if (!std::isfinite(v) || v != std::floor(v) || v < min)
    throw ConfigError(w.Text() + ": " + expected + ", found " + Describe(n));
  if (v > max)
    throw ConfigError(w.Text() + ": expected a whole number <= " + std::to_string(static_cast<unsigned long long>(max)) +
                      ", found " + Describe(n));
  return v;
}

// Edit distance with adjacent transpositions (optimal string alignment).
size_t Distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace detail

std::string NearMiss(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(1, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = detail::Distance(word, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

void ReadValue(const YAML::Node& n, const Where& w, double* v) {
  if (!n.IsScalar()) throw ConfigError(w.Text() + ": expected a number, found " + detail::Describe(n));
  double x = 0;
  try {
    x = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(w.Text() + ": expected a number, found " + detail::Describe(n));
  }
  if (!std::isfinite(x)) throw ConfigError(w.Text() + ": expected a finite number, found " + detail::Describe(n));
  *v = x;
}

void ReadValue(const YAML::Node& n, const Where& w, bool* v) {
  try {
    if (n.IsScalar()) {
      *v = n.as<bool>();
      return;
    }
  } catch (const YAML::Exception&) {
  }
  throw ConfigError(w.Text() + ": expected true or false, found " + detail::Describe(n));
}

void ReadValue(const YAML::Node& n, const Where& w, std::string* v) {
  if (!n.IsScalar()) throw ConfigError(w.Text() + ": expected a string, found " + detail::Describe(n));
  *v = n.Scalar();
}

void ReadValue(const YAML::Node& n, const Where& w, std::map<std::string, double>* v) {
  if (!n.IsMap() && !n.IsNull())
    throw ConfigError(w.Text() + ": expected a mapping of name: number, found " + detail::Describe(n));
  v->clear();
  if (n.IsNull()) return;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = it->first.Scalar();
    ReadValue(it->second, Where{w.file, detail::Line(it->first), detail::Join(w.path, name)}, &(*v)[name]);
  }
}

Reader::Reader(std::vector<Layer> layers, Origins* origins, std::string path, std::string file)
    : layers_(std::move(layers)), origins_(origins), path_(std::move(path)), file_(std::move(file)) {}

Reader::Found Reader::Find(const Layer& layer, const std::string& key) {
  Found f;
  if (!layer.node.IsMap()) return f;
  for (auto it = layer.node.begin(); it != layer.node.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      f.layer = &layer;
      f.value = it->second;
      f.line = detail::Line(it->first);
      return f;
    }
  return f;
}

Reader::Found Reader::Find(const std::string& key) const {
  for (auto l = layers_.rbegin(); l != layers_.rend(); ++l) {
    Found f = Find(*l, key);
    if (f.layer) return f;
  }
  return {};
}

void Reader::Missing(const std::string& key) {
  if (absent_ || !missing_.empty()) return;
  if (layers_.empty()) {
    missing_ = file_ + ": " + detail::Join(path_, key) + ": missing";
    return;
  }
  const Layer& last = layers_.back();
  missing_ = Where{last.file, detail::Line(last.node), detail::Join(last.path, key)}.Text() + ": missing";
}

Layer Reader::MappingLayer(const Found& f, const Layer& in, const std::string& key, std::vector<std::string> extra) {
  const Where w{in.file, f.line, detail::Join(in.path, key)};
  if (!f.value.IsMap() && !f.value.IsNull())
    throw ConfigError(w.Text() + ": expected a mapping, found " + detail::Describe(f.value));
  return Layer{f.value, in.file, w.path, std::move(extra)};
}

std::vector<Layer> Reader::SubLayers(const std::string& key, const std::vector<std::string>& extra) const {
  std::vector<Layer> sub;
  for (const Layer& l : layers_) {
    const Found f = Find(l, key);
    if (f.layer) sub.push_back(MappingLayer(f, l, key, extra));
  }
  return sub;
}

void Reader::Finish() const {
  for (const Layer& l : layers_) {
    if (!l.node.IsMap()) continue;
    std::vector<std::string> allowed;
    for (const auto& k : declared_)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) allowed.push_back(k);
    for (const auto& k : l.extra_keys)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) allowed.push_back(k);
    std::map<std::string, int> seen;
    for (auto it = l.node.begin(); it != l.node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : detail::Describe(it->first);
      const Where w{l.file, detail::Line(it->first), detail::Join(l.path, key)};
      const auto [first, fresh] = seen.emplace(key, w.line);
      if (!fresh) throw ConfigError(w.Text() + ": duplicate key (first on line " + std::to_string(first->second) + ")");
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string message = w.Text() + ": unknown key; allowed: ";
      for (size_t i = 0; i < allowed.size(); ++i) message += (i ? ", " : "") + allowed[i];
      if (allowed.empty()) message += "none";
      const std::string guess = NearMiss(key, allowed);
      if (!guess.empty()) message += "; did you mean " + guess + "?";
      throw ConfigError(message);
    }
  }
  if (!missing_.empty()) throw ConfigError(missing_);
}

Document::Document(YAML::Node node, std::string file, std::string path)
    : layers_{Layer{std::move(node), file, path, {}}}, file_(std::move(file)), path_(std::move(path)) {}

Document Document::Open(const std::string& file, const std::string& what, bool allow_base) {
  Document doc;
  doc.file_ = file;
  const YAML::Node root = LoadMap(file, what);
  if (allow_base) {
    for (auto it = root.begin(); it != root.end(); ++it) {
      if (it->first.Scalar() != "base") continue;
      std::string base;
      ReadValue(it->second, Where{file, detail::Line(it->first), "base"}, &base);
      const std::string base_path = Resolve(file, base);
      const YAML::Node below = LoadFile(base_path, what);
      if (!below.IsMap()) throw ConfigError(base_path + ": expected a mapping at the top level");
      for (auto b = below.begin(); b != below.end(); ++b)
        if (b->first.Scalar() == "base")
          throw ConfigError(Where{base_path, detail::Line(b->first), "base"}.Text() + ": a base file cannot have a base itself");
      doc.layers_.push_back(Layer{below, base_path, "", {}});
      break;
    }
  }
  doc.layers_.push_back(Layer{root, file, "", allow_base ? std::vector<std::string>{"base"} : std::vector<std::string>{}});
  return doc;
}

const Origin* Document::Find(const void* field) const {
  const auto it = origins_.find(field);
  return it == origins_.end() ? nullptr : &it->second;
}

std::string Document::Locate(const ConfigError& e) const {
  if (const auto* f = dynamic_cast<const FieldError*>(&e))
    if (const Origin* o = Find(f->field())) {
      const std::string element = f->element() >= 0 ? "[" + std::to_string(f->element()) + "]" : "";
      return Where{o->file, o->line, o->path + element}.Text() + ": " + f->problem();
    }
  return file_ + ": " + e.what();
}

}  // namespace s4c::yaml
