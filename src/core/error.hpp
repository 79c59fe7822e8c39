// Errors that reach the user: every message names where (file, key) and why.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace pdshell {

// A user-facing error. `where` is e.g. "case.yaml: shell.thickness"; `reason` says what is wrong.
class Error : public std::runtime_error {
 public:
  Error(const std::string& where, const std::string& reason)
      : std::runtime_error(where.empty() ? reason : where + ": " + reason),
        where_(where),
        reason_(reason) {}
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

  // An error that every process of a distributed run raises alike, because it follows a global
  // reduction (a NaN in the state, an unstable time step): reported once, by rank 0.
  static Error collective(const std::string& where, const std::string& reason) {
    Error e(where, reason);
    e.collective_ = true;
    return e;
  }
  bool is_collective() const { return collective_; }

 private:
  std::string where_;
  std::string reason_;
  bool collective_ = false;
};

// Where a case entry is, for messages: file and dotted path, "file: path.key".
struct Where {
  std::string file, path;
  std::string at(const std::string& key) const {
    const std::string p = path.empty() ? key : (key.empty() ? path : path + "." + key);
    return p.empty() ? file : file + ": " + p;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw Error(at(key), reason);
  }
};

// "a, b, c": the known names an error message lists.
inline std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace pdshell
