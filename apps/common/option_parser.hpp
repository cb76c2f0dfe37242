// SPDX-License-Identifier: BSD-3-Clause
// Reading a command line against a program's options (option_info.hpp):
// argv through CLI11 into raw text per key (each value is converted by its
// option, so every bad value gets one line naming the flag), --help laid
// out to the terminal, --config FILE, the "does not apply" checks and the
// library field -> flag lookup.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "option_info.hpp"
#include "usage_error.hpp"

namespace fingersmc::cli {

/// A program's texts around its options.
struct ProgramText {
  std::string name;         ///< "finger_sim"
  std::string version;      ///< "0.1.0"
  std::string description;  ///< the paragraph --help starts with
  std::string footer;       ///< sections after the options (two-space paragraphs are reflowed)
  bool has_config = false;  ///< offers --config FILE
};

/// What a command line gave, before any value is converted.
struct CommandLine {
  std::map<std::string, RawValue> given;      ///< from argv, by key
  std::map<std::string, RawValue> from_file;  ///< from the --config file
  std::string config_path;                    ///< empty: no --config
};

enum class ParseOutcome { run, exit_success };

/// Parses argv: on --help, --version or the hidden --list-keys FORMAT
/// prints to stdout and returns exit_success. A flag given twice, an
/// unknown one, a missing value and a value given to a switch are refused.
ParseOutcome readCommandLine(const ProgramText& program, const std::vector<OptionInfo>& options, int argc,
                             const char* const* argv, CommandLine& out);

/// --help at `width` columns.
std::string helpText(const ProgramText& program, const std::vector<OptionInfo>& options, std::size_t width);

/// The help text of one option (summary, unit, domain, default).
std::string optionHelp(const OptionInfo& o);

/// Refuses a given option that does not apply to the chosen controller or
/// integrator: "--gamma: does not apply to --controller pid (only to smc
/// and smc-model)".
void checkApplies(const std::vector<OptionInfo>& options, const std::map<std::string, RawValue>& values,
                  const std::string& controller, const std::string& integrator);

/// The flag ("--rtol") of the option that sets a library field named as
/// validate() names it ("plant.rtol"); empty when no option sets it.
std::string flagOfField(const std::vector<OptionInfo>& options, const std::string& field);

/// The generated fuzz inputs: "dict" (libFuzzer dictionary of the keys,
/// the choices and the file syntax) or "toml" (every key with its default).
std::string listKeys(const ProgramText& program, const std::vector<OptionInfo>& options,
                     const std::string& format);

}  // namespace fingersmc::cli
