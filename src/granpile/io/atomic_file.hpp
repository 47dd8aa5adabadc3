#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace granpile {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so an
/// interrupted run never leaves a half-written file under the final name. Throws
/// OutputError naming the path when the file cannot be written.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);
/// The same, for a file that `write` writes in pieces.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

}  // namespace granpile
