// SPDX-License-Identifier: BSD-3-Clause
// Bad input on a command line or in a config file, and where a raw value
// came from, so that every refusal is one line naming the flag (or the
// file:line and key) before what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace fingersmc::cli {

/// Bad input: what() is the whole line to print after "<program>: "
/// (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a raw value came from, for the error message.
struct Source {
  std::string file;  ///< empty: the command line
  int line = 0;
  std::string key;  ///< the long flag without "--", or the config key

  /// "--dt", or "run.toml:3: field 'dt'".
  std::string where() const {
    if (file.empty()) return "--" + key;
    return file + ":" + std::to_string(line) + ": field '" + key + "'";
  }
};

/// A value as typed, with its origin.
struct RawValue {
  std::string text;
  Source source;
};

/// Throws UsageError("<where>: <problem>").
[[noreturn]] inline void fail(const Source& s, const std::string& problem) {
  throw UsageError(s.where() + ": " + problem);
}

}  // namespace fingersmc::cli
