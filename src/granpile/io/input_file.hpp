#pragma once
/// readInputFile: the one way granpile reads a file it is given (a scenario, a checkpoint). It
/// reads only a regular file of bounded size: a directory, a FIFO or a device is refused before
/// it is opened (so a FIFO cannot block the run, nor an endless device grow its memory), and a
/// read that fails is an error, never an empty file.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace granpile {

/// The largest input file read.
inline constexpr std::size_t kMaxInputBytes = std::size_t{16} << 20;

/// The whole content of `path`, at most `maxBytes`. Throws InputError naming the file and what it
/// is (`what`: "scenario file", "checkpoint") when it is missing, not a regular file, larger
/// than `maxBytes`, or cannot be read.
std::string readInputFile(const std::filesystem::path& path, std::string_view what,
                          std::size_t maxBytes = kMaxInputBytes);

}  // namespace granpile
