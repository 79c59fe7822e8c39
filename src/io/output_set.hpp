// An output folder written all or nothing. A run writes its results into a staging folder
// beside the output folder, DIR.partial/, and only a run that completes moves it to DIR (the
// previous DIR, if any, is replaced in two renames). A failed run leaves DIR as it was: the
// previous complete result set, or nothing. An explicit run that fails (or is killed) after a
// checkpoint keeps DIR.partial/ with its checkpoint, to continue with --restart.
#pragma once
#include <filesystem>
#include <string>

namespace pdshell {

class OutputSet {
 public:
  // Creates DIR's parent and the staging folder (empty: a stale DIR.partial of a run that did not
  // complete is cleared, unless `keep_stage`: a restart from a checkpoint inside it). `key` names
  // the setting in errors ("-o" or "output.dir"). Throws pdshell::Error before any heavy work
  // when DIR cannot be created or written (its parent is a file, no permission, ...).
  // With `writes` false (the other processes of a distributed run) it does nothing.
  OutputSet(std::filesystem::path dir, const std::string& key, bool writes, bool keep_stage = false);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  const std::filesystem::path& dir() const { return dir_; }      // the final folder
  const std::filesystem::path& stage() const { return stage_; }  // where this run writes
  static std::filesystem::path stage_of(const std::filesystem::path& dir);

  // A continued run (--restart): the frames and snapshots of `from` (series/, snapshots/, a
  // finished DIR or an earlier DIR.partial) are linked (or copied) into the stage, so the
  // continued series is complete. Files of `from` are never modified.
  void adopt(const std::filesystem::path& from);
  // Keep the stage if the run fails: it holds a checkpoint to continue from. (A stage that this
  // run did not make, a DIR.partial it continues in, is never removed.)
  void keep_on_failure() { keep_ = true; }
  // The run completed: the stage becomes DIR.
  void commit();

 private:
  std::filesystem::path dir_, stage_;
  std::string key_;
  bool writes_ = true, committed_ = false, keep_ = false;
  bool fresh_ = false;  // made by this run (else a kept DIR.partial: never removed)
};

}  // namespace pdshell
