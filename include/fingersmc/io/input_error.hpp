// SPDX-License-Identifier: BSD-3-Clause
// The error of host code that reads user input (files, command lines): one
// line that names the file, the line and the field (host only, may throw).
#pragma once

#include <stdexcept>
#include <string>

namespace fingersmc::io {

/// Bad user input. what() is the one line to show the user, e.g.
///   data.csv:7: field 'pip_deg': not a number: "abc"
/// The parts are kept apart for callers that want them (line 0: the error
/// is about the whole file; field "": about no single field).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& problem)
      : std::runtime_error(format(file, line, field, problem)),
        file_(std::move(file)),
        line_(line),
        field_(std::move(field)),
        problem_(problem) {}

  /// The file (or other input name) the error is in.
  const std::string& file() const noexcept { return file_; }
  /// 1-based physical line of the file; 0 when no single line is at fault.
  int line() const noexcept { return line_; }
  /// The column or option at fault; empty when none is.
  const std::string& field() const noexcept { return field_; }
  /// What is wrong, without the location.
  const std::string& problem() const noexcept { return problem_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& field,
                            const std::string& problem) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!field.empty()) s += "field '" + field + "': ";
    s += problem;
    return s;
  }

  std::string file_;
  int line_ = 0;
  std::string field_;
  std::string problem_;
};

}  // namespace fingersmc::io
