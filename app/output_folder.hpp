#pragma once
/// The output folder of a run, written as one transaction: checked before anything is computed,
/// so that a run never mixes its files with another's, never writes onto its inputs, and finds
/// out at once that it cannot write; then filled beside its place and swapped in whole.

#include <filesystem>
#include <utility>
#include <vector>

namespace granpile {

/// A run writes into `staging()`, the folder DIR.running beside DIR, and `commit()` puts that
/// in DIR's place, replacing an earlier run there whole. A run that does not commit (a file
/// could not be written, the process was killed) leaves DIR as it was; a killed run leaves
/// DIR.running with its last checkpoint.
class OutputFolder {
 public:
  /// Checks DIR, or throws InputError saying why it cannot take the run:
  ///  - a folder that does not exist, or an empty one, is fine;
  ///  - one holding an earlier granpile run (its outputs, checkpoint and figures, nothing else)
  ///    is replaced only with `replace`;
  ///  - one holding anything else, a path that is not a folder, or one whose parent cannot be
  ///    written is refused.
  /// DIR.running, left by a run still going or killed, is refused unless it holds one of
  /// `inputs` (a killed run's checkpoint being resumed: the run continues in it) or `replace`.
  OutputFolder(std::filesystem::path dir, bool replace,
               const std::vector<std::filesystem::path>& inputs = {});
  /// Without a commit, removes what the run wrote into the staging folder (not its inputs).
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return dir_; }         ///< DIR, as given
  const std::filesystem::path& staging() const { return staging_; }  ///< where the run writes
  /// Moves the staging folder to DIR; the earlier run there is removed after it. Throws
  /// OutputError when the folders cannot be renamed (DIR is then as it was).
  void commit();

 private:
  std::filesystem::path dir_;
  std::filesystem::path target_;  ///< DIR's absolute path, its links resolved
  std::filesystem::path staging_;
  std::filesystem::path replaced_;  ///< where an earlier run waits while the new one moves in
  std::vector<std::filesystem::path> inputs_;
  /// Inputs found in the staging folder (a killed run's checkpoint, resumed) and their inode: one
  /// the run has not written anew is superseded by the run and removed at the commit.
  std::vector<std::pair<std::filesystem::path, unsigned long>> stagedInputs_;
  bool committed_ = false;
};

/// Throws InputError when `output` is one of `inputs` (the same file by another name too).
void refuseWritingOnto(const std::filesystem::path& output,
                       const std::vector<std::filesystem::path>& inputs, const char* option);

}  // namespace granpile
