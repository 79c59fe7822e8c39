// A YAML map reader that knows where it is: every error names the file and the dotted key, and
// finish() rejects keys nobody asked for, listing the known ones. Every settings struct reads its own
// section through one (its `read`), with its members' initialisers as the defaults.
#pragma once
#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/types.hpp"

namespace pdshell {

class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string path);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  Where here() const { return {file_, path_}; }       // this map's place, for later messages
  std::string where(const std::string& key) const;  // "file: path.key"
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  bool has(const std::string& key);
  YAML::Node raw(const std::string& key);  // marks the key as known; may be undefined

  double get_double(const std::string& key, double def);
  double require_double(const std::string& key);
  long get_int(const std::string& key, long def);
  long require_int(const std::string& key);
  bool get_bool(const std::string& key, bool def);
  std::string get_string(const std::string& key, const std::string& def);
  std::string require_string(const std::string& key);
  Vec3 get_vec3(const std::string& key, const Vec3& def);
  Vec3 require_vec3(const std::string& key);
  std::vector<std::string> get_string_list(const std::string& key);  // scalar or list

  YamlMap require_map(const std::string& key);
  YamlMap get_map(const std::string& key);  // empty map if absent

  // Throws on keys never asked for. Call after reading everything.
  void finish() const;

  // Converts a scalar node, naming `where` on failure.
  static double to_double(const YAML::Node& n, const std::string& where);

 private:
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> known_;
};

// Input numbers beyond this magnitude are refused (no physical input in SI or mm-N-MPa units
// comes near it; products of larger ones overflow).
constexpr double kMaxInputMagnitude = 1e30;

// Throws Error("file:line: a.b.key", "duplicate key ...") for a key given twice in one map
// (yaml-cpp keeps both and a lookup finds the first).
void check_unique_keys(const YAML::Node& doc, const std::string& file);

// Applies "a.b.c=value" overrides (dotted YAML keys; list items by index) to a document.
void apply_override(YAML::Node root, const std::string& assignment, const std::string& file);

}  // namespace pdshell
