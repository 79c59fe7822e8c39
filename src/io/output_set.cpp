#include "io/output_set.hpp"

#include <unistd.h>

#include <system_error>

#include "core/error.hpp"

namespace pdshell {

namespace fs = std::filesystem;

fs::path OutputSet::stage_of(const fs::path& dir) {
  fs::path d = dir.lexically_normal();
  if (d.has_filename() == false) d = d.parent_path();  // "out/case/" -> "out/case"
  fs::path s = d;
  s += ".partial";
  return s;
}

OutputSet::OutputSet(fs::path dir, const std::string& key, bool writes, bool keep_stage)
    : dir_(std::move(dir)), key_(key), writes_(writes) {
  stage_ = stage_of(dir_);
  if (!writes_) return;
  auto fail = [&](const fs::path& p, const std::string& why) {
    throw Error(key_, "cannot create the output folder " + dir_.string() + " (" + p.string() +
                          ": " + why + ")");
  };
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) fail(dir_, "exists and is not a folder");
  const fs::path parent = fs::absolute(stage_, ec).parent_path();
  fs::create_directories(parent, ec);
  if (ec) fail(parent, ec.message());
  if (!fs::is_directory(parent, ec)) fail(parent, "not a folder");
  if (keep_stage && fs::is_directory(stage_, ec)) return;  // continuing in it: not fresh
  fresh_ = true;
  fs::remove_all(stage_, ec);
  if (ec) fail(stage_, "cannot clear it: " + ec.message());
  fs::create_directory(stage_, ec);
  if (ec) fail(stage_, ec.message());
  if (::access(stage_.c_str(), W_OK | X_OK) != 0) fail(stage_, "not writable");
}

OutputSet::~OutputSet() {
  if (!writes_ || committed_ || keep_ || !fresh_) return;
  std::error_code ec;  // best effort: the run's own error is what the user sees
  fs::remove_all(stage_, ec);
}

void OutputSet::adopt(const fs::path& from) {
  if (!writes_) return;
  std::error_code ec;
  if (fs::equivalent(from, stage_, ec)) return;  // continuing inside the stage itself
  for (const char* sub : {"series", "snapshots"}) {
    const fs::path src = from / sub;
    if (!fs::is_directory(src, ec)) continue;
    fs::create_directories(stage_ / sub);
    for (const auto& e : fs::directory_iterator(src)) {
      if (!e.is_regular_file()) continue;
      const fs::path dst = stage_ / sub / e.path().filename();
      if (fs::exists(dst, ec)) continue;
      // Every writer replaces files by rename, so a hard link never lets it touch `from`.
      fs::create_hard_link(e.path(), dst, ec);
      if (ec) fs::copy_file(e.path(), dst);
    }
  }
}

void OutputSet::commit() {
  if (!writes_ || committed_) return;
  std::error_code ec;
  fs::path old = stage_;
  old.replace_extension(".old");
  if (fs::exists(dir_, ec)) {
    fs::remove_all(old, ec);
    fs::rename(dir_, old, ec);
    if (ec)
      throw Error(key_, "cannot replace the output folder " + dir_.string() + ": " + ec.message() +
                            " (the complete results are in " + stage_.string() + ")");
  }
  fs::rename(stage_, dir_, ec);
  if (ec)
    throw Error(key_, "cannot move the results to " + dir_.string() + ": " + ec.message() +
                          " (they are in " + stage_.string() + ")");
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace pdshell
