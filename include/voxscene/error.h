// The project's exception hierarchy. Library code throws these with messages that
// name the file, key or value at fault; `main` catches them once and prints one line.
#pragma once

#include <stdexcept>
#include <string>

namespace voxscene {

// Base of every error a user can cause and fix (bad input, bad config, missing file).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A config file or flag value is wrong: unknown key, wrong type, out of range.
class ConfigError : public Error {
 public:
  using Error::Error;
};

// A file could not be read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

// A file was read but its content is malformed (JSON syntax, missing field, NaN, ...).
class FormatError : public Error {
 public:
  using Error::Error;
};

// Always-on invariant check for programming errors (not user errors): prints both values.
[[noreturn]] void checkFailed(const char* file, int line, const std::string& what);

}  // namespace voxscene

#define VOX_CHECK(cond)                                                      \
  do {                                                                       \
    if (!(cond)) ::voxscene::checkFailed(__FILE__, __LINE__, "CHECK(" #cond ")"); \
  } while (0)

#define VOX_CHECK_EQ(a, b)                                                          \
  do {                                                                              \
    const auto& vox_a_ = (a);                                                       \
    const auto& vox_b_ = (b);                                                       \
    if (!(vox_a_ == vox_b_))                                                        \
      ::voxscene::checkFailed(__FILE__, __LINE__,                                   \
                              "CHECK_EQ(" #a ", " #b "): " + std::to_string(vox_a_) + \
                                  " vs " + std::to_string(vox_b_));                 \
  } while (0)
