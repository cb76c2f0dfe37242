// SPDX-License-Identifier: BSD-3-Clause
// How both command lines end: the body's status, or for what it throws one
// printable line on stderr and 2 for bad input, 1 for anything else.
#pragma once

#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>

namespace fingersmc::cli {

/// Prints "<program>: <what>" on stderr as one printable line; returns status.
int reportFailure(const char* program, int status, const std::string& what);

/// A program's own exceptions: {status, line} for one it knows, else nothing.
using FailureClassifier = std::function<std::optional<std::pair<int, std::string>>(const std::exception&)>;

/// Runs body. UsageError (and OutputPathError) and io::InputError are bad
/// input (2); `classify` sees every other std::exception first; the rest,
/// out of memory included, is 1. The atomic writer's destructor has already
/// removed its temporary file when this reports.
int exitStatus(const char* program, const std::function<int()>& body, const FailureClassifier& classify = {});

}  // namespace fingersmc::cli
