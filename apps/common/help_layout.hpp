// SPDX-License-Identifier: BSD-3-Clause
// --help laid out for the reader's terminal: the width from COLUMNS or the
// terminal (80 when neither says), and text wrapped so that no line is
// wider.
#pragma once

#include <cstddef>
#include <string>

namespace fingersmc::cli {

/// COLUMNS when it is a number, else the width of the terminal on stdout,
/// else 80; never below 40 (a narrower help is not readable).
std::size_t helpWidth();

/// Stands for a space that wrapText() does not break at (printed as ' ').
inline constexpr char kNoBreakSpace = '\x1f';

/// text wrapped at spaces to lines of at most `width` characters: the
/// first line starts after `first_indent` characters already on it, the
/// others with `indent` spaces. A word longer than a line is cut.
std::string wrapText(const std::string& text, std::size_t width, std::size_t first_indent,
                     std::size_t indent);

/// A block of preformatted text (--help's footer) fitted to `width`:
/// paragraphs indented by two spaces are reflowed; other lines are kept,
/// and wrapped with their indentation when too long.
std::string fitBlock(const std::string& block, std::size_t width);

}  // namespace fingersmc::cli
