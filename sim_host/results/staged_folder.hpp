// A results folder that is replaced whole or not at all. A command that writes a results
// folder (`greenwave run`, `greenwave baseline`) writes into a fresh folder beside its --out,
// <out>.partial-<pid>, and moves it into place only when it has finished:
//   - over an existing folder, renameat2(RENAME_EXCHANGE) swaps the two in one step (ext4,
//     tmpfs, xfs, btrfs), so <out> is at every moment either the old result or the new one;
//     the old one, now at the staging path, is then removed. Where the file system cannot
//     exchange (EINVAL), the old folder is renamed aside to <out>.previous-<pid> first, the new
//     one renamed in, and the old one removed (if the second rename fails the old one is put back);
//   - a run that fails or is interrupted moves its partial result to <out>.incomplete
//     (replacing an earlier one there) and leaves <out> as it was;
//   - a command refused before it produced anything removes its staging folder.
// A host killed with SIGKILL leaves <out>.partial-<pid>, with whatever it had written.
// Since --out is replaced as a whole, an existing --out must be empty or a results folder
// (it has a summary.json): anything else is refused, never deleted.
#pragma once

#include <string>

namespace gw::sim {

class StagedFolder {
 public:
  // "" when `final_dir` may be replaced by a staged folder, else what is wrong (without the
  // "--out DIR: " the caller puts in front): it exists and is not a directory, is a mount
  // point, is not empty and not a results folder, or its parent cannot hold the staging folder
  // (checked by creating and removing it: the OS reason, e.g. "cannot create the directory:
  // Permission denied"). Creates missing parent folders.
  static std::string check(const std::string& final_dir);

  StagedFolder() = default;
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  // Leaves the staging folder where it is (nothing is deleted implicitly).
  ~StagedFolder() = default;

  // check(), then creates the staging folder. "" or the message (as check()).
  std::string open(const std::string& final_dir);
  // Where the command writes; the --out it will replace.
  const std::string& path() const { return staging_; }
  const std::string& final_path() const { return final_; }

  // Moves the staging folder into place. "" or what failed (then the staging folder, or
  // the previous result, is where the message says).
  std::string commit();
  // Moves the staging folder to <out>.incomplete. Returns that path, or "" with `error` set
  // (the partial result then stays at path()).
  std::string keep_incomplete(std::string& error);
  // Removes the staging folder (a command refused before it produced anything).
  void discard();

  // The swap itself, for the tests: `exchange` false takes the rename-aside path.
  static std::string swap_into_place(const std::string& staging, const std::string& final_dir, bool exchange);

 private:
  std::string staging_, final_;
  bool done_ = false;
};

}  // namespace gw::sim
