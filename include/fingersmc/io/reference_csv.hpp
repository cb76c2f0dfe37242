// SPDX-License-Identifier: BSD-3-Clause
// Reading sampled joint angles from CSV (spec 6). Host only: it
// allocates and throws InputError on bad input.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fingersmc/io/input_error.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::io {

/// Sampled reference angles, converted to SI: t_s[k] in seconds, strictly
/// increasing; theta_rad[k] the MCP, PIP, DIP angles at t_s[k] in radians.
struct ReferenceData {
  std::string path;  ///< where the data came from (used in error messages)
  std::vector<double> t_s;
  std::vector<JointVector<double>> theta_rad;
};

/// The column names the reader looks for (spec 6; data/README.md).
inline constexpr const char* kTimeColumn = "t_s";
inline constexpr const char* kJointColumns[kJoints] = {"mcp_deg", "pip_deg", "dip_deg"};

/// Parses reference CSV text. `name` is used in error messages only.
///
/// Format:
/// - A header row, then one row per sample; fields separated by commas,
///   ASCII spaces and tabs around a field ignored, no quoting.
/// - Columns matched by name: `t_s` (seconds) and `mcp_deg`, `pip_deg`,
///   `dip_deg` (degrees), in any order. Other columns are allowed and
///   ignored (a frame number, a second camera, ...); a column name given
///   twice is an error, since which one is meant is unclear.
/// - Accepted: LF or CRLF line endings, a UTF-8 byte-order mark, blank lines
///   (anywhere) and comment lines whose first non-blank character is `#`.
/// - Values: decimal numbers as std::from_chars reads them (an optional
///   leading `+` allowed), nothing after the number.
///
/// Throws InputError naming file, line and field for: an empty file (no
/// header), a header without data rows, a missing or duplicate column, a row
/// with the wrong number of fields, an empty, non-numeric or non-finite
/// value, and a time that is not strictly after the previous one.
ReferenceData parseReferenceCsv(std::string_view text, const std::string& name);

/// Reads the file at `path` and parses it (parseReferenceCsv); an
/// unreadable file is an InputError too.
ReferenceData readReferenceCsv(const std::string& path);

}  // namespace fingersmc::io
