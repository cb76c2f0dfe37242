// SPDX-License-Identifier: BSD-3-Clause
// The config file of a command line (--config FILE): `key = value` lines,
// a TOML subset. The keys are the long flags without "--"; each refusal
// names file:line and the key.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "usage_error.hpp"

namespace fingersmc::cli {

/// What the reader needs to know of the program's options.
struct ConfigKeys {
  /// True for a key the program has (the long flag without "--").
  std::function<bool(const std::string& key)> known;
  /// True for a key whose value is a path: a relative one is taken
  /// relative to the config file's folder ("-", standard output, is kept).
  std::function<bool(const std::string& key)> is_path;
};

/// Reads `path` into {key: value as typed}. Value forms: "quoted string"
/// (no escapes), [a, b, c] array (read as a,b,c), or bare; '#' starts a
/// comment; '_' in a key stands for '-'. An unknown key, a key given
/// twice, a section ([...]) and a nested "config" key are errors; so are a
/// directory, an unreadable file and one over 1 MiB (named by --config).
std::map<std::string, RawValue> readConfigFile(const std::string& path, const ConfigKeys& keys);

}  // namespace fingersmc::cli
