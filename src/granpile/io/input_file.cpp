#include "granpile/io/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

std::string_view kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string readInputFile(const std::filesystem::path& path, std::string_view what,
                          std::size_t maxBytes) {
  const std::string name = path.string();
  const auto fail = [&](const std::string& problem) {
    return InputError(fmt::format("{}: cannot read the {}: {}", name, what, problem));
  };
  struct stat info {};
  if (::stat(name.c_str(), &info) != 0) throw fail(std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw fail(fmt::format("it is {}", kindOf(info.st_mode)));
  if (static_cast<std::size_t>(info.st_size) > maxBytes) {
    throw fail(fmt::format("it holds {} bytes, more than the {} read", info.st_size, maxBytes));
  }
  const Descriptor file{::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) throw fail(std::strerror(errno));
  // The size stat gives may be 0 for files the kernel makes up (/proc): read to the end, but never
  // past maxBytes.
  std::string content;
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(file.fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail(std::strerror(errno));
    }
    if (content.size() + static_cast<std::size_t>(n) > maxBytes) {
      throw fail(fmt::format("it holds more than the {} bytes read", maxBytes));
    }
    content.append(buffer, static_cast<std::size_t>(n));
  }
  return content;
}

}  // namespace granpile
