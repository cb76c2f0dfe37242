// SPDX-License-Identifier: BSD-3-Clause
// Reference CSV reader (spec 6; format in fingersmc/io/reference_csv.hpp).
#include "fingersmc/io/reference_csv.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "fingersmc/constants.hpp"

namespace fingersmc::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      return fields;
    }
    fields.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

// A field as it may appear in a one-line message: printable ASCII, other
// bytes as \xHH (a binary file must not put control codes on the user's
// terminal), cut short after max_chars input characters.
std::string printable(std::string_view s, std::size_t max_chars) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max_chars; ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b >= 0x20 && b < 0x7F) {
      out += static_cast<char>(b);
    } else {
      out += "\\x";
      out += kHex[b >> 4];
      out += kHex[b & 0xF];
    }
  }
  if (s.size() > max_chars) out += "...";
  return out;
}

// Shows a field in a message: quoted, printable, at most 40 characters.
std::string quoted(std::string_view s) { return "\"" + printable(s, 40) + "\""; }

// The header's names for a message: the first ones, up to about 80
// characters, then how many there are in all.
std::string joined(const std::vector<std::string_view>& names) {
  constexpr std::size_t kMax = 80;
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string name = printable(names[i], 20);
    if (s.size() + name.size() + 1 > kMax) {
      return s + ",... (" + std::to_string(names.size()) + " fields)";
    }
    if (i > 0) s += ",";
    s += name;
  }
  return s;
}

// One decimal number, the whole field, finite.
double parseNumber(std::string_view field, const std::string& name, int line, const char* column) {
  if (field.empty()) throw InputError(name, line, column, "empty value");
  std::string_view digits = field;
  // std::from_chars rejects a leading '+'; a spreadsheet may write one.
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+')
    digits.remove_prefix(1);
  double value = 0.0;
  const char* first = digits.data();
  const char* last = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range)
    throw InputError(name, line, column, "out of range: " + quoted(field));
  if (ec != std::errc() || ptr != last)
    throw InputError(name, line, column, "not a number: " + quoted(field));
  if (!std::isfinite(value)) throw InputError(name, line, column, "not finite: " + quoted(field));
  return value;
}

std::string formatSeconds(double t) {
  std::ostringstream os;
  os.precision(17);
  os << t;
  return os.str();
}

/// The columns the reader takes, in this order: t_s and the three joints.
constexpr std::size_t kWanted = 1 + kJoints;
constexpr std::array<const char*, kWanted> kWantedColumns = {kTimeColumn, kJointColumns[0], kJointColumns[1],
                                                             kJointColumns[2]};

/// The field index of each wanted column in the header row on line
/// line_no; a column missing or given twice is an InputError.
std::array<std::size_t, kWanted> findColumns(const std::vector<std::string_view>& fields,
                                             const std::string& name, int line_no) {
  std::array<std::size_t, kWanted> column{};
  for (std::size_t w = 0; w < kWanted; ++w) {
    std::size_t found = fields.size();
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (fields[f] != kWantedColumns[w]) continue;
      if (found != fields.size()) {
        throw InputError(name, line_no, kWantedColumns[w],
                         "column given twice (fields " + std::to_string(found + 1) + " and " +
                             std::to_string(f + 1) + ")");
      }
      found = f;
    }
    if (found == fields.size()) {
      throw InputError(name, line_no, kWantedColumns[w],
                       "missing column (the header has: " + joined(fields) + ")");
    }
    column[w] = found;
  }
  return column;
}

}  // namespace

ReferenceData parseReferenceCsv(std::string_view text, const std::string& name) {
  ReferenceData data;
  data.path = name;
  // A UTF-8 byte-order mark, as spreadsheet programs write it.
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());

  const auto& wanted = kWantedColumns;
  std::array<std::size_t, kWanted> column{};  // field index of t_s and the three joints
  std::size_t field_count = 0;
  bool have_header = false;
  int header_line = 0;
  int previous_line = 0;

  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;  // blank or comment line

    std::vector<std::string_view> fields = splitFields(line);
    if (!have_header) {
      have_header = true;
      header_line = line_no;
      field_count = fields.size();
      column = findColumns(fields, name, line_no);
      continue;
    }

    if (fields.size() != field_count) {
      throw InputError(name, line_no, "",
                       "expected " + std::to_string(field_count) + " fields as in the header (line " +
                           std::to_string(header_line) + "), found " + std::to_string(fields.size()));
    }
    const double t = parseNumber(fields[column[0]], name, line_no, wanted[0]);
    JointVector<double> theta;
    for (int j = 0; j < kJoints; ++j) {
      const std::size_t w = static_cast<std::size_t>(j) + 1;
      theta(j) = parseNumber(fields[column[w]], name, line_no, wanted[w]) * Constants<double>::deg_to_rad;
    }
    if (!data.t_s.empty() && !(t > data.t_s.back())) {
      throw InputError(name, line_no, kTimeColumn,
                       "time " + formatSeconds(t) + " s is not after " + formatSeconds(data.t_s.back()) +
                           " s on line " + std::to_string(previous_line) +
                           " (times must be strictly increasing)");
    }
    data.t_s.push_back(t);
    data.theta_rad.push_back(theta);
    previous_line = line_no;
  }

  if (!have_header) throw InputError(name, 0, "", "empty file: no header row");
  if (data.t_s.empty()) {
    throw InputError(name, header_line, "", "no data rows after the header");
  }
  return data;
}

ReferenceData readReferenceCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "", "is a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path, 0, "",
                     std::string("cannot open: ") + (err != 0 ? std::strerror(err) : "unknown error"));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, 0, "", "read error");
  return parseReferenceCsv(text, path);
}

}  // namespace fingersmc::io
