// SPDX-License-Identifier: BSD-3-Clause
// Text helpers shared by the command-line programs (finger_sim,
// finger_sweep): how a value is quoted in a message, how a number is
// printed, and how an error becomes the one printable line on stderr
// (bad input gets one clear line).
#pragma once

#include <string>

namespace fingersmc::cli {

/// s in single quotes for a message: control characters and non-ASCII
/// bytes as \xNN, cut with "..." after about 60 characters.
std::string quoted(const std::string& s);

/// s without leading and trailing spaces, tabs and carriage returns.
std::string trimmed(const std::string& s);

/// The shortest text that reads back as x (std::to_chars: "3e-04").
std::string shortestNumber(double x);

/// shortestNumber with the exponent unpadded ("3e-4", "1e+6"): the form
/// --help prints defaults and domains in.
std::string compactNumber(double x);

/// The message as one printable line: control characters and bytes that
/// are not UTF-8 (a binary file quoted by a reader) become \xNN, and a line
/// longer than 280 bytes is cut with "...", since the location comes first.
std::string printableLine(const std::string& what);

}  // namespace fingersmc::cli
