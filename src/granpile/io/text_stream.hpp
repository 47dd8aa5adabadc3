#pragma once
/// TextStream: text formatted into a buffer that is passed on to a file a few MiB at a time, so
/// that a large output file (contacts.csv of a million-grain pile is over half a gigabyte) never
/// sits whole in memory.

#include <cstddef>
#include <iterator>
#include <ostream>
#include <string>

namespace granpile {

class TextStream {
 public:
  explicit TextStream(std::ostream& file) : file_(file) {}
  TextStream(const TextStream&) = delete;
  TextStream& operator=(const TextStream&) = delete;
  ~TextStream() { flush(); }

  /// Where to format the text (fmt::format_to).
  std::back_insert_iterator<std::string> it() { return std::back_inserter(buffer_); }
  /// Between two records: passes the buffer on once it holds kChunk bytes.
  void pass() {
    if (buffer_.size() >= kChunk) flush();
  }
  /// Passes on what the buffer holds.
  void flush() {
    file_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{4} << 20;
  std::ostream& file_;
  std::string buffer_;
};

}  // namespace granpile
