// SPDX-License-Identifier: BSD-3-Clause
#include "config_file.hpp"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_text.hpp"

namespace fingersmc::cli {
namespace {

namespace fs = std::filesystem;

/// The whole file, refused with --config's name when it is not a readable
/// file of at most 1 MiB; a UTF-8 byte order mark is dropped.
std::string readWhole(const std::string& path) {
  const Source flag{"", 0, "config"};
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(flag, ("'" + path + "'") + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(flag, "cannot read " + ("'" + path + "'") + ": " + std::strerror(errno));
  // A config file is a few hundred bytes; a huge one is a mistake (the
  // wrong file), refused before it is read into memory.
  constexpr std::uintmax_t kMaxBytes = 1u << 20;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxBytes) {
    fail(flag, ("'" + path + "'") + " is " + std::to_string(size) + " bytes; a config file is at most 1 MiB");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  return text;
}

/// The value of one line without its quotes, brackets or comment.
std::string valueOf(std::string value, const Source& here) {
  if (!value.empty() && value[0] == '"') {
    const auto close = value.find('"', 1);
    if (close == std::string::npos) fail(here, "missing closing '\"'");
    const std::string rest = trimmed(value.substr(close + 1));
    if (!rest.empty() && rest[0] != '#') fail(here, "unexpected text after the closing '\"'");
    return value.substr(1, close - 1);
  }
  const auto hash = value.find('#');
  if (hash != std::string::npos) value = trimmed(value.substr(0, hash));
  if (!value.empty() && value[0] == '[') {
    if (value.back() != ']') fail(here, "missing closing ']'");
    value = value.substr(1, value.size() - 2);
  }
  return value;
}

}  // namespace

std::map<std::string, RawValue> readConfigFile(const std::string& path, const ConfigKeys& keys) {
  const std::string text = readWhole(path);
  const fs::path base = fs::path(path).parent_path();
  std::map<std::string, RawValue> values;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    Source here{path, number, ""};
    auto locate = [&](const std::string& problem) -> UsageError {
      return UsageError(path + ":" + std::to_string(number) + ": " + problem);
    };
    if (line.find('\0') != std::string::npos)
      throw locate("binary data (a NUL byte); expected 'key = value'");
    const std::string t = trimmed(line);
    if (t.empty() || t[0] == '#') continue;
    if (t[0] == '[') throw locate("sections are not supported; put every key at the top level");
    const auto eq = t.find('=');
    if (eq == std::string::npos) throw locate("expected 'key = value' (got " + quoted(t) + ")");
    std::string key = trimmed(t.substr(0, eq));
    for (char& c : key) {
      if (c == '_') c = '-';  // TOML habit: fault_mu means fault-mu
    }
    here.key = key;
    if (key.empty()) throw locate("missing key before '='");
    if (key == "config") fail(here, "a config file cannot include another one");
    if (!keys.known(key)) fail(here, "unknown key (the keys are the long flags without '--'; see --help)");
    std::string value = valueOf(trimmed(t.substr(eq + 1)), here);
    if (value.empty()) fail(here, "missing value after '='");
    if (keys.is_path(key) && value != "-" && fs::path(value).is_relative()) {
      value = (base / value).lexically_normal().string();  // relative to the config file
    }
    const auto prev = values.find(key);
    if (prev != values.end()) {
      fail(here, "given twice (first on line " + std::to_string(prev->second.source.line) + ")");
    }
    values[key] = RawValue{value, here};
  }
  return values;
}

}  // namespace fingersmc::cli
