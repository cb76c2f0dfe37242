// SPDX-License-Identifier: BSD-3-Clause
// What --help, the config reader, the "does not apply" checks and the
// fuzz dictionary know of one option, whatever it sets (option_table.hpp
// adds how it sets it).
#pragma once

#include <string>
#include <vector>

namespace fingersmc::cli {

/// The sections of --help, in the order they are printed.
enum class Group { run, controller, plant, fault, sensor, output };

/// The heading of a section ("RUN").
const char* groupTitle(Group g) noexcept;

struct OptionInfo {
  std::string key;      ///< the long flag without "--"; also the config key
  std::string metavar;  ///< "S", "L|L1,L2,L3"; empty for a switch
  Group group = Group::run;
  std::string summary;       ///< what it sets ("Control sampling time")
  std::string unit;          ///< SI unit ("s"); empty: none
  std::string domain;        ///< the checked domain as --help shows it ("> 0"); empty: any
  std::string detail;        ///< more after the domain (", one for all joints or MCP,PIP,DIP")
  std::string default_text;  ///< the default, read from the defaults at run time; empty: none shown
  std::string default_note;  ///< where the default comes from ("spec 7"); empty: none
  std::string example;       ///< a valid config-file value (the default in file syntax)
  /// The library fields it sets, as their validate() reports name them
  /// (prefixes: "plant.rtol", "smc.lambda_per_s"), so that a value the
  /// library refuses is reported with the flag.
  std::vector<std::string> fields;
  /// The controllers (or integrators) it applies to, by their names on the
  /// command line; empty: all.
  std::vector<std::string> controllers;
  std::vector<std::string> integrators;
  std::vector<std::string> choices;  ///< the names a choice takes
  bool is_path = false;              ///< relative values in a config file are relative to it

  bool isSwitch() const noexcept { return metavar.empty(); }
};

}  // namespace fingersmc::cli
