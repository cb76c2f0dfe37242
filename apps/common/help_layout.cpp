// SPDX-License-Identifier: BSD-3-Clause
#include "help_layout.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

namespace fingersmc::cli {
namespace {

constexpr std::size_t kDefaultWidth = 80;
constexpr std::size_t kMinWidth = 40;

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

std::size_t indentOf(const std::string& line) {
  const auto b = line.find_first_not_of(' ');
  return b == std::string::npos ? line.size() : b;
}

}  // namespace

std::size_t helpWidth() {
  if (const char* env = std::getenv("COLUMNS")) {
    std::size_t n = 0;
    const char* end = env + std::strlen(env);
    const auto r = std::from_chars(env, end, n);
    if (r.ec == std::errc() && r.ptr == end && n > 0) return n < kMinWidth ? kMinWidth : n;
  }
  winsize ws{};
  if (::isatty(STDOUT_FILENO) == 1 && ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) {
    return ws.ws_col < kMinWidth ? kMinWidth : ws.ws_col;
  }
  return kDefaultWidth;
}

std::string wrapText(const std::string& text, std::size_t width, std::size_t first_indent,
                     std::size_t indent) {
  std::string out;
  std::size_t col = first_indent;
  bool line_empty = true;
  const std::size_t room = width > indent ? width - indent : 1;
  for (std::string w : words(text)) {
    for (;;) {
      const std::size_t need = line_empty ? w.size() : w.size() + 1;
      if (col + need <= width) {
        if (!line_empty) out += ' ';
        out += w;
        col += need;
        line_empty = false;
        break;
      }
      if (!line_empty || col > indent) {
        out += '\n' + std::string(indent, ' ');
        col = indent;
        line_empty = true;
        continue;
      }
      // A word wider than the whole line: cut it.
      out += w.substr(0, room);
      w.erase(0, room);
      col += room;
      line_empty = false;
    }
  }
  std::replace(out.begin(), out.end(), kNoBreakSpace, ' ');
  return out;
}

std::string fitBlock(const std::string& block, std::size_t width) {
  std::istringstream in(block);
  std::string line;
  std::string out;
  // A paragraph is kept as written when it fits, else reflowed.
  std::string paragraph;
  std::string as_written;
  bool fits = true;
  auto flush = [&]() {
    if (paragraph.empty()) return;
    out += fits ? as_written : "  " + wrapText(paragraph, width, 2, 2) + "\n";
    paragraph.clear();
    as_written.clear();
    fits = true;
  };
  while (std::getline(in, line)) {
    const std::size_t ind = indentOf(line);
    if (ind == 2 && line.size() > 2) {
      paragraph += (paragraph.empty() ? "" : " ") + line.substr(2);
      as_written += line + "\n";
      fits = fits && line.size() <= width;
      continue;
    }
    flush();
    if (line.size() <= width) {
      out += line + "\n";
    } else {
      const std::size_t keep = ind + 2 < width / 2 ? ind + 2 : 2;
      out += std::string(ind, ' ') + wrapText(line.substr(ind), width, ind, keep) + "\n";
    }
  }
  flush();
  return out;
}

}  // namespace fingersmc::cli
