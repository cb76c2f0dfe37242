// SPDX-License-Identifier: BSD-3-Clause
// The reference reader's errors are one short, printable line that says
// what is wrong and where, whatever the input: a
// library user prints what() as it is, so the reader itself must not quote
// a megabyte header or raw binary bytes into it.
#include <catch2/catch.hpp>
#include <string>

#include "fingersmc/io/reference_csv.hpp"

namespace {

// 300 characters: room for a path, a line number, a field name and a short
// quote of the bad value; anything longer is a dump of the input.
constexpr std::size_t kMaxMessage = 300;

bool printableAscii(const std::string& s) {
  for (char c : s) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b >= 0x7F) return false;
  }
  return true;
}

std::string messageOf(const std::string& text) {
  try {
    (void)fingersmc::io::parseReferenceCsv(text, "data.csv");
  } catch (const fingersmc::io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a header of a million fields gives a short error message", "[reliability][io]") {
  std::string text;
  for (int i = 0; i < 1000000; ++i) text += "x,";
  text += "\n0,1,2,3\n";
  const std::string msg = messageOf(text);
  REQUIRE(!msg.empty());
  CHECK(msg.rfind("data.csv:1: field 't_s': missing column", 0) == 0);
  CHECK(msg.size() <= kMaxMessage);
}

TEST_CASE("a binary header gives a printable error message", "[reliability][io]") {
  std::string text = "t_s,\x01\x02\x1b[31m,\xff\xfe,mcp_deg\r\n0,1,2,3\n";
  const std::string msg = messageOf(text);
  REQUIRE(!msg.empty());
  CHECK(msg.rfind("data.csv:1: ", 0) == 0);
  CHECK(printableAscii(msg));
}

TEST_CASE("a binary value gives a printable error message", "[reliability][io]") {
  std::string text = "t_s,mcp_deg,pip_deg,dip_deg\n0,1\x1b[2J,2,3\n";
  const std::string msg = messageOf(text);
  REQUIRE(!msg.empty());
  CHECK(msg.rfind("data.csv:2: field 'mcp_deg': not a number", 0) == 0);
  CHECK(printableAscii(msg));
}
