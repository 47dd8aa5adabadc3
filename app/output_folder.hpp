#pragma once
/// The output folder of a run: checked before anything is computed, so that a run never mixes
/// its files with another's, never writes onto its inputs, and finds out at once that it cannot
/// write.

#include <filesystem>
#include <vector>

namespace granpile {

/// Makes `dir` ready for a run's outputs, or throws InputError saying why it cannot be:
///  - a folder that does not exist is created, an empty one is used;
///  - a folder holding an earlier granpile run (its outputs, checkpoint and figures, nothing
///    else) is refused unless `replace`, and then the earlier run's files are removed first,
///    except those in `inputs`;
///  - a folder holding anything else, a path that is not a folder, or a folder that cannot be
///    written is refused.
void prepareOutputFolder(const std::filesystem::path& dir, bool replace,
                         const std::vector<std::filesystem::path>& inputs = {});

/// Throws InputError when `output` is one of `inputs` (the same file by another name too).
void refuseWritingOnto(const std::filesystem::path& output,
                       const std::vector<std::filesystem::path>& inputs, const char* option);

}  // namespace granpile
