#pragma once
/// The exception types granpile throws, and its one assertion macro.
///
/// InputError: the user's input is wrong (file, key, value); caught by the CLI, exit 2.
/// OutputError: a file could not be written (a full disk, a folder gone); exit 5.
/// A run whose numerics fail is not an exception: it ends RelaxEnding::Aborted with a reason.
/// GRANPILE_ASSERT: a programmer error; active unless NDEBUG.

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace granpile {

/// Bad user input: the message names the file, line where known, the key and what is allowed.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be written; names it and why.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granpile

#ifdef NDEBUG
#define GRANPILE_ASSERT(cond, msg) ((void)0)
#else
#define GRANPILE_ASSERT(cond, msg)                                                                \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::fprintf(stderr, "%s:%d: assertion failed: %s (%s)\n", __FILE__, __LINE__, #cond, msg); \
      std::abort();                                                                               \
    }                                                                                             \
  } while (0)
#endif
