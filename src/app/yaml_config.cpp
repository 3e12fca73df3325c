#include "deckland/app/yaml_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace deckland::app {
namespace {

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// A short rendering of what was found, for error messages.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) {
    return "nothing (null)";
  }
  if (n.IsScalar()) {
    return fmt::format("'{}'", n.Scalar());
  }
  if (n.IsSequence()) {
    return fmt::format("a list of {} items", n.size());
  }
  return "a mapping";
}

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

/// Whether `s` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most
/// U+10FFFF). Strings read from a file end up in JSON outputs (run.json, summary.json), whose
/// writer rejects anything else.
bool is_utf8(const std::string& s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      return false;
    }
    if (n - i < len) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return false;
    }
    i += len;
  }
  return true;
}

bool parse_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) {
    return false;
  }
  const std::string& s = n.Scalar();
  if (s.empty()) {
    return false;
  }
  // YAML spellings of infinity/NaN are rejected as config values.
  std::size_t pos = 0;
  try {
    out = std::stod(s, &pos);
  } catch (const std::exception&) {
    return false;
  }
  return pos == s.size() && std::isfinite(out);
}

}  // namespace

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path,
                 std::shared_ptr<std::set<std::string>> read_keys,
                 std::shared_ptr<std::map<std::string, std::string>> origins)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      read_keys_(std::move(read_keys)),
      origins_(std::move(origins)) {
  // Keys are read as strings (finish(), the randomize and set sections): a key that is a
  // list, a mapping or null is an error here, before yaml-cpp's bad conversion could be.
  if (!node_.IsMap()) {
    return;
  }
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(fmt::format("{}: {}: expected keys that are strings, got {} as a key",
                                    location(path_, line_of(kv.first)),
                                    path_.empty() ? "top level" : path_, describe(kv.first)));
    }
  }
}

std::string YamlMap::location(const std::string& full_key, int line) const {
  // The longest overridden prefix of the key (the key itself, or a mapping above it).
  std::string prefix = full_key;
  while (!prefix.empty()) {
    const auto it = origins_->find(prefix);
    if (it != origins_->end()) {
      return it->second;
    }
    const auto dot = prefix.rfind('.');
    prefix = dot == std::string::npos ? std::string() : prefix.substr(0, dot);
  }
  return fmt::format("{}:{}", file_, line);
}

YamlMap YamlMap::load_file(const std::string& path) {
  // A directory opens as a stream that reads nothing, which would parse as an empty mapping.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(fmt::format("{}: expected a file, got a directory", path));
  }
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the file", path));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), path);
}

YamlMap YamlMap::load_string(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}: invalid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    throw ConfigError(fmt::format("{}:{}: expected a mapping at the top level, got {}", source,
                                  line_of(root), describe(root)));
  }
  return YamlMap(root, source, "", std::make_shared<std::set<std::string>>(),
                 std::make_shared<std::map<std::string, std::string>>());
}

std::string YamlMap::where(const std::string& key) const {
  int line = line_of(node_);
  if (node_.IsMap() && node_[key].IsDefined()) {
    line = line_of(node_[key]);
  }
  return fmt::format("{}: {}", location(join_path(path_, key), line), join_path(path_, key));
}

void YamlMap::fail(const std::string& key, const std::string& expected,
                   const YAML::Node& found) const {
  const int line = found.IsDefined() ? line_of(found) : line_of(node_);
  throw ConfigError(fmt::format("{}: {}: expected {}, got {}",
                                location(join_path(path_, key), line), join_path(path_, key),
                                expected, describe(found)));
}

const YAML::Node* YamlMap::lookup(const std::string& key) {
  read_keys_->insert(join_path(path_, key));
  if (!node_.IsMap()) {
    return nullptr;
  }
  // yaml-cpp's operator[] on a const node does not insert.
  const YAML::Node& cn = node_;
  YAML::Node child = cn[key];
  if (!child.IsDefined()) {
    return nullptr;
  }
  scratch_.reset(child);  // reset, not operator=, which would overwrite the referenced node
  return &scratch_;
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node& cn = node_;
  return cn.IsMap() && cn[key].IsDefined();
}

YamlMap YamlMap::map(const std::string& key) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr || n->IsNull()) {
    return YamlMap(YAML::Node(YAML::NodeType::Map), file_, join_path(path_, key), read_keys_,
                   origins_);
  }
  if (!n->IsMap()) {
    fail(key, "a mapping", *n);
  }
  return YamlMap(*n, file_, join_path(path_, key), read_keys_, origins_);
}

void YamlMap::number(const std::string& key, double& out, double min, double max) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  double v = 0.0;
  if (!parse_double(*n, v) || v < min || v > max) {
    fail(key, fmt::format("a number in [{}, {}]", min, max), *n);
  }
  out = v;
}

void YamlMap::integer(const std::string& key, int& out, int min, int max) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  double v = 0.0;
  if (!parse_double(*n, v) || std::floor(v) != v || v < min || v > max) {
    fail(key, fmt::format("an integer in [{}, {}]", min, max), *n);
  }
  out = static_cast<int>(v);
}

void YamlMap::seed(const std::string& key, std::uint64_t& out) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  const std::string s = n->IsScalar() ? n->Scalar() : std::string();
  std::size_t pos = 0;
  unsigned long long v = 0;
  bool ok = !s.empty() && s[0] != '-';
  if (ok) {
    try {
      v = std::stoull(s, &pos, 10);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || pos != s.size()) {
    fail(key, "a non-negative integer seed", *n);
  }
  out = v;
}

void YamlMap::boolean(const std::string& key, bool& out) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  const std::string s = n->IsScalar() ? n->Scalar() : std::string();
  if (s == "true" || s == "True" || s == "yes" || s == "on") {
    out = true;
  } else if (s == "false" || s == "False" || s == "no" || s == "off") {
    out = false;
  } else {
    fail(key, "true or false", *n);
  }
}

void YamlMap::string(const std::string& key, std::string& out) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  if (!n->IsScalar()) {
    fail(key, "a string", *n);
  }
  if (!is_utf8(n->Scalar())) {
    fail(key, "a UTF-8 string", *n);
  }
  out = n->Scalar();
}

void YamlMap::choice(const std::string& key, std::string& out,
                     std::initializer_list<const char*> allowed) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  std::string options;
  for (const char* a : allowed) {
    options += options.empty() ? "" : "|";
    options += a;
    if (n->IsScalar() && n->Scalar() == a) {
      out = a;
      return;
    }
  }
  fail(key, fmt::format("one of {}", options), *n);
}

void YamlMap::numbers(const std::string& key, std::vector<double>& out, std::size_t length,
                      double min, double max) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  const std::string expected = fmt::format("a list of {} numbers in [{}, {}]", length, min, max);
  if (!n->IsSequence() || n->size() != length) {
    fail(key, expected, *n);
  }
  std::vector<double> values;
  for (const auto& item : *n) {
    double v = 0.0;
    if (!parse_double(item, v) || v < min || v > max) {
      fail(key, expected, item);
    }
    values.push_back(v);
  }
  out = std::move(values);
}

std::vector<YamlMap> YamlMap::list_of_maps(const std::string& key) {
  const YAML::Node* n = lookup(key);
  std::vector<YamlMap> maps;
  if (n == nullptr) {
    return maps;
  }
  if (!n->IsSequence()) {
    fail(key, "a list of mappings", *n);
  }
  std::size_t i = 0;
  for (const auto& item : *n) {
    const std::string item_key = fmt::format("{}[{}]", key, i++);
    if (!item.IsMap()) {
      fail(item_key, "a mapping", item);
    }
    read_keys_->insert(join_path(path_, item_key));
    maps.emplace_back(YamlMap(item, file_, join_path(path_, item_key), read_keys_, origins_));
  }
  return maps;
}

void YamlMap::points2(const std::string& key, std::vector<std::array<double, 2>>& out) {
  const YAML::Node* n = lookup(key);
  if (n == nullptr) {
    return;
  }
  const char* expected = "a list of [x, y] pairs of numbers";
  if (!n->IsSequence()) {
    fail(key, expected, *n);
  }
  std::vector<std::array<double, 2>> pts;
  for (const auto& item : *n) {
    std::array<double, 2> p{};
    if (!item.IsSequence() || item.size() != 2 || !parse_double(item[0], p[0]) ||
        !parse_double(item[1], p[1])) {
      fail(key, expected, item);
    }
    pts.push_back(p);
  }
  out = std::move(pts);
}

void YamlMap::finish() const {
  if (!node_.IsMap()) {
    return;
  }
  // A key written twice: yaml-cpp keeps the first and would drop the second unseen.
  std::vector<std::pair<std::string, int>> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    for (const auto& [k, line] : seen) {
      if (k == key) {
        throw ConfigError(fmt::format(
            "{}: {}: expected each key once, got '{}' again (first at line {})",
            location(join_path(path_, key), line_of(kv.first)), join_path(path_, key), key, line));
      }
    }
    seen.emplace_back(key, line_of(kv.first));
    if (read_keys_->count(join_path(path_, key)) == 0) {
      throw ConfigError(fmt::format("{}: {}: expected a known key, got an unknown key '{}'",
                                    location(join_path(path_, key), line_of(kv.first)),
                                    join_path(path_, key), key));
    }
  }
}

void YamlMap::apply_override(const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(fmt::format("--set {}: expected key.path=value, got no '='", assignment));
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("--set {}: invalid YAML value: {}", assignment, e.msg));
  }
  YAML::Node cur = node_;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) {
      throw ConfigError(fmt::format("--set {}: empty key in '{}'", assignment, path));
    }
    if (dot == std::string::npos) {
      cur[part] = value;
      (*origins_)[join_path(path_, path)] = origin.empty() ? "--set " + assignment : origin;
      break;
    }
    YAML::Node next = cur[part];
    if (!next.IsDefined() || next.IsNull()) {
      cur[part] = YAML::Node(YAML::NodeType::Map);
      next = cur[part];
      // A mapping the override made has no line in the file: errors about it name the
      // override (the first one that made it).
      origins_->emplace(join_path(path_, path.substr(0, dot)),
                        origin.empty() ? "--set " + assignment : origin);
    } else if (!next.IsMap()) {
      throw ConfigError(
          fmt::format("--set {}: '{}' is not a mapping in {}", assignment, part, file_));
    }
    cur.reset(next);
    start = dot + 1;
  }
}

}  // namespace deckland::app
