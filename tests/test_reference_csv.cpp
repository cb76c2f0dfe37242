// SPDX-License-Identifier: BSD-3-Clause
// Reference CSV reader (spec 6; format in fingersmc/io/reference_csv.hpp):
// the accepted variants, and each malformed case with its own message.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fingersmc/io/reference_csv.hpp"

using fingersmc::io::InputError;
using fingersmc::io::parseReferenceCsv;
using fingersmc::io::readReferenceCsv;
using fingersmc::io::ReferenceData;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::string sourcePath(const std::string& rel) { return std::string(FINGERSMC_SOURCE_DIR) + "/" + rel; }

// The InputError a parse raises (fails the test when none is raised).
InputError errorOf(const std::string& text) {
  try {
    (void)parseReferenceCsv(text, "data.csv");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text);
  return InputError("", 0, "", "");
}

}  // namespace

TEST_CASE("reads the default data in radians") {
  const ReferenceData d = readReferenceCsv(sourcePath("data/index_finger_closing.csv"));
  REQUIRE(d.t_s.size() == 13);
  REQUIRE(d.theta_rad.size() == 13);
  CHECK(d.path == sourcePath("data/index_finger_closing.csv"));
  // from_chars is correctly rounded: the parsed time equals the literal, and
  // the conversion to radians is one multiplication (exact comparison).
  CHECK(d.t_s[1] == 0.080);
  CHECK(d.t_s[12] == 0.960);
  CHECK(d.theta_rad[0](0) == 10.857 * kDegToRad);
  CHECK(d.theta_rad[0](1) == 14.488 * kDegToRad);
  CHECK(d.theta_rad[12](2) == 70.320 * kDegToRad);
}

TEST_CASE("accepts a BOM, CRLF, comments, blank lines, any column order and extra columns") {
  const ReferenceData d = readReferenceCsv(sourcePath("tests/data/reference_bom_crlf.csv"));
  REQUIRE(d.t_s.size() == 3);
  CHECK(d.t_s[0] == 0.0);
  CHECK(d.t_s[2] == 0.16);
  CHECK(d.theta_rad[0](0) == 10.0 * kDegToRad);  // columns matched by name
  CHECK(d.theta_rad[0](2) == 5.0 * kDegToRad);
  CHECK(d.theta_rad[1](1) == 16.5 * kDegToRad);  // leading '+'
  CHECK(d.theta_rad[2](0) == 12.25 * kDegToRad);
}

TEST_CASE("accepts text without a final newline and with a comment before the header") {
  const auto d =
      parseReferenceCsv("# made by hand\n\nt_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n1e-1,4,5,-6.5e0", "x");
  REQUIRE(d.t_s.size() == 2);
  CHECK(d.t_s[1] == 0.1);
  CHECK(d.theta_rad[1](2) == -6.5 * kDegToRad);
}

TEST_CASE("an empty file is an error") {
  for (const char* text : {"", "\n\n", "\xEF\xBB\xBF", "# only a comment\r\n"}) {
    const InputError e = errorOf(text);
    CHECK(std::string(e.what()) == "data.csv: empty file: no header row");
    CHECK(e.line() == 0);
  }
}

TEST_CASE("a header without data rows is an error") {
  const InputError e = errorOf("# c\nt_s,mcp_deg,pip_deg,dip_deg\n\n# nothing\n");
  CHECK(std::string(e.what()) == "data.csv:2: no data rows after the header");
  CHECK(e.line() == 2);
}

TEST_CASE("a missing column is named") {
  const InputError e = errorOf("t_s,mcp_deg,dip_deg\n0,1,2\n");
  CHECK(std::string(e.what()) ==
        "data.csv:1: field 'pip_deg': missing column (the header has: t_s,mcp_deg,dip_deg)");
  CHECK(e.field() == "pip_deg");
  CHECK(e.line() == 1);
  // A header of numbers (no header row at all) misses t_s first.
  CHECK(errorOf("0,1,2,3\n").field() == "t_s");
  // Matching is exact: another unit is another column.
  CHECK(errorOf("t_ms,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n").field() == "t_s");
}

TEST_CASE("a column given twice is an error") {
  const InputError e = errorOf("t_s,mcp_deg,pip_deg,dip_deg,pip_deg\n0,1,2,3,4\n");
  CHECK(std::string(e.what()) == "data.csv:1: field 'pip_deg': column given twice (fields 3 and 5)");
}

TEST_CASE("a row with the wrong number of fields is an error") {
  const InputError few = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n0.1,1,2\n");
  CHECK(std::string(few.what()) == "data.csv:3: expected 4 fields as in the header (line 1), found 3");
  CHECK(few.field().empty());
  const InputError many = errorOf("t_s,mcp_deg,pip_deg,dip_deg\r\n0,1,2,3,\r\n");
  CHECK(std::string(many.what()) == "data.csv:2: expected 4 fields as in the header (line 1), found 5");
}

TEST_CASE("a non-numeric value names its line and column") {
  const InputError e = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n# c\n0.1,1,abc,3\n");
  CHECK(std::string(e.what()) == "data.csv:4: field 'pip_deg': not a number: \"abc\"");
  CHECK(e.file() == "data.csv");
  CHECK(e.line() == 4);
  CHECK(e.field() == "pip_deg");
  CHECK(e.problem() == "not a number: \"abc\"");
  // Trailing junk after a number, a comma decimal and a unit are rejected.
  CHECK(std::string(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1.5x,2,3\n").what()) ==
        "data.csv:2: field 'mcp_deg': not a number: \"1.5x\"");
  CHECK(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3 deg\n").field() == "dip_deg");
  CHECK(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0s,1,2,3\n").field() == "t_s");
  CHECK(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,++3\n").problem() == "not a number: \"++3\"");
  CHECK(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,0x10\n").problem() == "not a number: \"0x10\"");
}

TEST_CASE("an empty value is an error") {
  const InputError e = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1, ,3\n");
  CHECK(std::string(e.what()) == "data.csv:2: field 'pip_deg': empty value");
}

TEST_CASE("a non-finite or out-of-range value is an error") {
  for (const char* v : {"nan", "inf", "-inf", "NaN", "infinity"}) {
    const InputError e = errorOf(std::string("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,") + v + "\n");
    CHECK(std::string(e.what()) == std::string("data.csv:2: field 'dip_deg': not finite: \"") + v + "\"");
  }
  CHECK(std::string(errorOf("t_s,mcp_deg,pip_deg,dip_deg\n1e999,1,2,3\n").what()) ==
        "data.csv:2: field 't_s': out of range: \"1e999\"");
}

TEST_CASE("time must be strictly increasing") {
  const InputError dec = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n0.2,1,2,3\n\n0.1,1,2,3\n");
  CHECK(std::string(dec.what()) ==
        "data.csv:5: field 't_s': time 0.10000000000000001 s is not after 0.20000000000000001 s on line 3 "
        "(times must be strictly increasing)");
  CHECK(dec.line() == 5);
  CHECK(dec.field() == "t_s");
  // A repeated time is rejected too (the fit needs distinct times).
  try {
    (void)readReferenceCsv(sourcePath("tests/data/reference_duplicate_time.csv"));
    FAIL("duplicate time accepted");
  } catch (const InputError& e) {
    CHECK(e.line() == 4);
    CHECK(e.field() == "t_s");
    CHECK_THAT(e.what(),
               Catch::Contains("reference_duplicate_time.csv:4: field 't_s': time 0.080000000000000002 s "
                               "is not after 0.080000000000000002 s on line 3"));
  }
}

TEST_CASE("an unreadable file is an error naming it") {
  const std::string missing = sourcePath("tests/data/no_such_file.csv");
  CHECK_THROWS_WITH(readReferenceCsv(missing), missing + ": cannot open: No such file or directory");
  CHECK_THROWS_WITH(readReferenceCsv(sourcePath("tests/data")),
                    sourcePath("tests/data") + ": is a directory, not a CSV file");
}

TEST_CASE("a long bad field is shortened in the message") {
  const std::string junk(100, 'x');
  const InputError e = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2," + junk + "\n");
  CHECK(e.problem() == "not a number: \"" + std::string(40, 'x') + "...\"");
}

TEST_CASE("bytes that are not printable ASCII are escaped in the message") {
  // The message is one printable line even for a binary file: a terminal
  // must not receive control codes from it.
  const InputError e = errorOf("t_s,mcp_deg,pip_deg,dip_deg\n0,1\x1b[2J,2,\xff\n");
  CHECK(std::string(e.what()) == "data.csv:2: field 'mcp_deg': not a number: \"1\\x1b[2J\"");
}

TEST_CASE("a missing column lists a long header only in part") {
  std::string header;
  for (int i = 0; i < 1000; ++i) header += "col" + std::to_string(i) + ",";
  const InputError e = errorOf(header + "t_s\n");
  const std::string msg = e.what();
  CHECK(e.field() == "mcp_deg");
  CHECK_THAT(msg,
             Catch::StartsWith("data.csv:1: field 'mcp_deg': missing column (the header has: col0,col1,"));
  CHECK_THAT(msg, Catch::EndsWith(",... (1001 fields))"));
  CHECK(msg.size() < 200);
}
