#include "core/yaml_map.hpp"

#include <cctype>
#include <cmath>
#include <map>

namespace pdshell {

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw Error(file_ + (path_.empty() ? "" : ": " + path_), "expected a map of keys");
}

std::string YamlMap::where(const std::string& key) const { return here().at(key); }

void YamlMap::fail(const std::string& key, const std::string& reason) const {
  // A missing key is often a misspelt one: name the keys present that nobody asked for.
  std::string extra;
  if (reason.rfind("missing", 0) == 0 && node_ && node_.IsMap())
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!known_.count(k)) extra += (extra.empty() ? "" : ", ") + k;
    }
  throw Error(where(key), extra.empty() ? reason : reason + "; unknown key(s) here: " + extra);
}

bool YamlMap::has(const std::string& key) {
  known_.insert(key);
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node YamlMap::raw(const std::string& key) {
  known_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node();
  return node_[key];
}

double YamlMap::to_double(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw Error(where, "expected a number");
  const std::string s = n.Scalar();
  // YAML's own spellings of the special values (.nan, .inf, -.Inf, ...).
  std::string low;
  for (char ch : s) low += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (low == ".nan" || low == ".inf" || low == "+.inf" || low == "-.inf")
    throw Error(where, "expected a finite number, got '" + s + "'");
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    if (pos != s.size()) throw std::invalid_argument(s);
    if (!std::isfinite(v)) throw Error(where, "expected a finite number, got '" + s + "'");
    if (std::abs(v) > kMaxInputMagnitude)
      throw Error(where, "'" + s + "' is out of range: input numbers are limited to +-1e30 (check "
                         "the units)");
    return v;
  } catch (const std::out_of_range&) {
    throw Error(where, "expected a finite number, got '" + s + "' (beyond the range of a double)");
  } catch (const std::logic_error&) {
    throw Error(where, "expected a number, got '" + s + "'");
  }
}

double YamlMap::get_double(const std::string& key, double def) {
  return has(key) ? to_double(node_[key], where(key)) : def;
}

double YamlMap::require_double(const std::string& key) {
  if (!has(key)) fail(key, "missing required key (a number)");
  return to_double(node_[key], where(key));
}

long YamlMap::get_int(const std::string& key, long def) {
  return has(key) ? require_int(key) : def;
}

long YamlMap::require_int(const std::string& key) {
  if (!has(key)) fail(key, "missing required key (an integer)");
  const double v = to_double(node_[key], where(key));
  if (v != std::floor(v) || std::abs(v) > 9e15) fail(key, "expected an integer");
  return static_cast<long>(v);
}

bool YamlMap::get_bool(const std::string& key, bool def) {
  if (!has(key)) return def;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string YamlMap::get_string(const std::string& key, const std::string& def) {
  if (!has(key)) return def;
  if (!node_[key].IsScalar()) fail(key, "expected a string");
  return node_[key].Scalar();
}

std::string YamlMap::require_string(const std::string& key) {
  if (!has(key)) fail(key, "missing required key (a string)");
  return get_string(key, "");
}

Vec3 YamlMap::get_vec3(const std::string& key, const Vec3& def) {
  return has(key) ? require_vec3(key) : def;
}

Vec3 YamlMap::require_vec3(const std::string& key) {
  if (!has(key)) fail(key, "missing required key (a list of 3 numbers)");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a list of 3 numbers, e.g. [0, 0, 1]");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = to_double(n[i], where(key) + "[" + std::to_string(i) + "]");
  return v;
}

std::vector<std::string> YamlMap::get_string_list(const std::string& key) {
  std::vector<std::string> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) fail(key, "expected a name or a list of names");
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, "expected a list of names");
    out.push_back(e.Scalar());
  }
  return out;
}

YamlMap YamlMap::require_map(const std::string& key) {
  if (!has(key)) fail(key, "missing required section");
  if (!node_[key].IsMap()) fail(key, "expected a map of keys");
  return YamlMap(node_[key], file_, path_.empty() ? key : path_ + "." + key);
}

YamlMap YamlMap::get_map(const std::string& key) {
  if (!has(key)) return YamlMap(YAML::Node(YAML::NodeType::Map), file_, path_.empty() ? key : path_ + "." + key);
  return require_map(key);
}

void YamlMap::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (known_.count(k)) continue;
    std::string list;
    for (const auto& kn : known_) list += (list.empty() ? "" : ", ") + kn;
    throw Error(where(k), "unknown key (known here: " + list + ")");
  }
}

namespace {

// Aliases (*a) make the document a graph that a walk expands: nested ones grow it
// exponentially (a 600-byte file can stand for 9⁹ nodes). Every later walk of the case reader
// visits no more than this first one, so its budget protects them all.
constexpr long kMaxYamlNodes = 1000000;

void check_unique_keys(const YAML::Node& n, const std::string& file, const std::string& path,
                       long& visits) {
  if (++visits > kMaxYamlNodes)
    throw Error(file, "the document expands to more than 1000000 YAML nodes (nested aliases?): "
                      "a case file is far smaller");
  if (n.IsMap()) {
    std::map<std::string, int> seen;  // key -> line (1-based)
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      const int line = kv.first.Mark().line + 1;
      const std::string where = path.empty() ? k : path + "." + k;
      if (auto it = seen.find(k); it != seen.end())
        throw Error(file + ":" + std::to_string(line) + ": " + where,
                    "duplicate key (first given on line " + std::to_string(it->second) + ")");
      seen[k] = line;
      check_unique_keys(kv.second, file, where, visits);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_unique_keys(n[i], file, path + "." + std::to_string(i), visits);
  }
}

}  // namespace

void check_unique_keys(const YAML::Node& doc, const std::string& file) {
  long visits = 0;
  check_unique_keys(doc, file, "", visits);
}

void apply_override(YAML::Node root, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set " + assignment, "expected key=value, e.g. shell.thickness=0.01");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw Error("--set " + assignment, "cannot parse the value '" + value + "': " + e.msg +
                                           " (quote it, e.g. --set 'name=\"a: b\"')");
  }
  auto prefix = [&](std::size_t n) {  // the first n parts, dotted
    std::string out;
    for (std::size_t k = 0; k < n; ++k) out += (k ? "." : "") + parts[k];
    return out;
  };
  // Walk down with plain nodes (yaml-cpp nodes are handles, assignment through them edits root).
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const std::string& p = parts[i];
    if (cur.IsSequence()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (*end != '\0' || idx < 0 || idx >= static_cast<long>(cur.size()))
        throw Error("--set " + assignment, "'" + p + "' is not an index of the list " + file +
                                               ": " + prefix(i) + " (it has " +
                                               std::to_string(cur.size()) + " items, from 0)");
      chain.push_back(cur[idx]);
    } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
      if (!cur[p] || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(cur[p]);
    } else {
      throw Error("--set " + assignment,
                  "'" + prefix(i) + "' is a value, not a map: it has no key '" + p + "'");
    }
  }
  YAML::Node last = chain.back();
  if (last.IsScalar()) {
    throw Error("--set " + assignment, "'" + prefix(parts.size() - 1) +
                                           "' is a value, not a map: it has no key '" +
                                           parts.back() + "'");
  }
  if (last.IsSequence()) {
    char* end = nullptr;
    const long idx = std::strtol(parts.back().c_str(), &end, 10);
    if (*end != '\0' || idx < 0 || idx >= static_cast<long>(last.size()))
      throw Error("--set " + assignment, "'" + parts.back() + "' is not an index of the list " +
                                             file + ": " + prefix(parts.size() - 1) +
                                             " (it has " + std::to_string(last.size()) +
                                             " items, from 0)");
    last[idx] = parsed;
  } else {
    last[parts.back()] = parsed;
  }
}

}  // namespace pdshell
