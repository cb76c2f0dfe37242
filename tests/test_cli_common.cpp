// SPDX-License-Identifier: BSD-3-Clause
// The shared CLI library (apps/common/): each parser's accepted forms and
// its refusal, the domain text against the domain check, shortest defaults,
// help wrapping, the config reader, the option table's "does not apply"
// and field lookup, and the atomic writer's commit, failure and cleanup.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <algorithm>
#include <variant>

#include "atomic_output.hpp"
#include "config_file.hpp"
#include "controller_options.hpp"
#include "help_layout.hpp"
#include "option_parser.hpp"
#include "option_table.hpp"
#include "value_parsers.hpp"

namespace cli = fingersmc::cli;
namespace fs = std::filesystem;

namespace {

cli::RawValue flag(const std::string& text, const std::string& key = "x") {
  return cli::RawValue{text, cli::Source{"", 0, key}};
}

/// The message a call throws, or "" when it does not throw.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh folder under the test's working folder.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::current_path() / ("test_cli_common_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("numbers: finite, the whole text, the domain with its message", "[cli]") {
  CHECK(cli::parseNumber(flag(" 1.5e-3 "), cli::Domain::positive()) == 1.5e-3);
  CHECK(cli::parseNumber(flag("+2"), cli::Domain::any()) == 2.0);
  CHECK(std::signbit(cli::parseNumber(flag("-0"), cli::Domain::nonNegative())) == false);
  CHECK(refusal([] { cli::parseNumber(flag("1.5s"), cli::Domain::any()); }) ==
        "--x: expected a number (got '1.5s')");
  CHECK(refusal([] { cli::parseNumber(flag("0x10"), cli::Domain::any()); }) ==
        "--x: expected a number (got '0x10')");
  CHECK(refusal([] { cli::parseNumber(flag(""), cli::Domain::any()); }) ==
        "--x: expected a number (got an empty value)");
  CHECK(refusal([] { cli::parseNumber(flag("nan"), cli::Domain::any()); }) ==
        "--x: must be a finite number (got 'nan')");
  CHECK(refusal([] { cli::parseNumber(flag("1e999"), cli::Domain::any()); }) ==
        "--x: number out of range (got '1e999')");
  CHECK(refusal([] { cli::parseNumber(flag("-1"), cli::Domain::positive()); }) ==
        "--x: must be positive (got -1)");
  CHECK(refusal([] { cli::parseNumber(flag("-1e-9"), cli::Domain::nonNegative()); }) ==
        "--x: must not be negative (got -1e-9)");
}

TEST_CASE("a domain's help text and its check agree at the edges", "[cli]") {
  using Sign = cli::Domain::Sign;
  const cli::Domain half_open = cli::Domain::interval(Sign::positive, 1e-15, 1.0, false);
  CHECK(half_open.help("R") == "1e-15 <= R < 1");
  CHECK(refusal([&] { cli::parseNumber(flag("1e-15"), half_open); }).empty());
  CHECK(refusal([&] { cli::parseNumber(flag("0.999"), half_open); }).empty());
  CHECK(refusal([&] { cli::parseNumber(flag("1"), half_open); }) ==
        "--x: must be at least 1e-15 and below 1 (got 1)");
  CHECK(refusal([&] { cli::parseNumber(flag("1e-16"), half_open); }) ==
        "--x: must be at least 1e-15 and below 1 (got 1e-16)");
  // The sign comes first: 0 gets the plainer message.
  CHECK(refusal([&] { cli::parseNumber(flag("0"), half_open); }) == "--x: must be positive (got 0)");
  const cli::Domain closed = cli::Domain::interval(Sign::any, 0.0, 1.0, true);
  CHECK(closed.help("P") == "0..1");
  CHECK(refusal([&] { cli::parseNumber(flag("1"), closed); }).empty());
  CHECK(refusal([&] { cli::parseNumber(flag("1.5"), closed); }) == "--x: must be between 0 and 1 (got 1.5)");
  CHECK(cli::Domain::positive().help("S") == "> 0");
  CHECK(cli::Domain::nonNegative().help("S") == ">= 0");
}

TEST_CASE("lists, joints, ranges, whole numbers, booleans and choices", "[cli]") {
  CHECK(cli::parseJointList(flag("50"), cli::Domain::positive()) ==
        fingersmc::JointVector<double>(50, 50, 50));
  CHECK(cli::parseJointList(flag("1, 2 ,3"), cli::Domain::positive()) ==
        fingersmc::JointVector<double>(1, 2, 3));
  CHECK(refusal([] { cli::parseJointList(flag("1,2"), cli::Domain::positive()); }) ==
        "--x: expected 1 or 3 comma-separated numbers (got 2 in '1,2')");
  CHECK(refusal([] { cli::parseJointList(flag("1,-1,2"), cli::Domain::nonNegative()); }) ==
        "--x: value 2 must not be negative (got -1)");
  const cli::Range r = cli::parseRange(flag("1e-3,2e-3"), cli::Domain::nonNegative());
  CHECK((r.min == 1e-3 && r.max == 2e-3));
  CHECK(refusal([] { cli::parseRange(flag("2e-3,1e-3"), cli::Domain::nonNegative()); }) ==
        "--x: MIN 0.002 is above MAX 0.001");
  CHECK(refusal([] { cli::parseRange(flag("1,2,3"), cli::Domain::nonNegative()); }) ==
        "--x: expected a value or MIN,MAX (got 3 values in '1,2,3')");
  CHECK(cli::parseWhole(flag("10"), 0, 10) == 10);
  CHECK(refusal([] { cli::parseWhole(flag("11"), 0, 10); }) == "--x: must be between 0 and 10 (got 11)");
  CHECK(refusal([] { cli::parseWhole(flag("1.5"), 0, 10); }) == "--x: expected a whole number (got '1.5')");
  // Too large for 64 bits is outside the range too, not "not a number".
  CHECK(refusal([] { cli::parseWhole(flag("99999999999999999999"), 0, 10); }) ==
        "--x: must be between 0 and 10 (got 99999999999999999999)");
  CHECK(cli::parseWholeUnsigned(flag("18446744073709551615"), 0, UINT64_MAX) == UINT64_MAX);
  CHECK(cli::parseBool(flag("1")));
  CHECK_FALSE(cli::parseBool(flag("false")));
  CHECK(refusal([] { cli::parseBool(flag("maybe")); }) == "--x: expected true or false (got 'maybe')");
  const cli::ChoiceTable<int> table = {{"a", 1}, {"bb", 2}};
  CHECK(cli::parseChoice(flag(" bb "), table) == 2);
  CHECK(refusal([&] { cli::parseChoice(flag("c"), table); }) == "--x: expected one of a, bb (got 'c')");
  CHECK(std::string(cli::choiceName(table, 2)) == "bb");
}

TEST_CASE("defaults in --help: shortest round trip, exponent unpadded", "[cli]") {
  CHECK(cli::compactNumber(3e-4) == "3e-4");
  CHECK(cli::compactNumber(0.001) == "0.001");
  CHECK(cli::compactNumber(1e6) == "1e+6");
  CHECK(cli::compactNumber(1e-300) == "1e-300");
  CHECK(cli::compactNumber(200) == "200");
  CHECK(cli::shortestNumber(3e-4) == "3e-04");  // messages keep to_chars' text
  CHECK(cli::jointText({3e-3, 3e-4, 4e-5}) == "0.003,3e-4,4e-5");
  CHECK(cli::jointText({50, 50, 50}) == "50");
}

TEST_CASE("help text wraps at spaces to the width, no line wider", "[cli]") {
  const std::string text = "one two three four five six seven eight nine ten eleven twelve";
  for (std::size_t width : {20u, 33u, 60u}) {
    const std::string w = cli::wrapText(text, width, 4, 4);
    std::istringstream lines(w);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
      CHECK((first ? line.size() + 4 : line.size()) <= width);
      first = false;
    }
  }
  CHECK(cli::wrapText("a b c", 80, 0, 2) == "a b c");
  CHECK(cli::wrapText("aaa bbb", 5, 0, 2) == "aaa\n  bbb");
  // A no-break space keeps a unit together and prints as a space.
  const std::string unit = std::string("x [N") + cli::kNoBreakSpace + "m]";
  CHECK(cli::wrapText(unit, 6, 0, 0) == "x\n[N m]");
  // A paragraph that fits is kept as written; one that does not is reflowed.
  CHECK(cli::fitBlock("HEAD\n  short line\n", 80) == "HEAD\n  short line\n");
  CHECK(cli::fitBlock("  aaaa bbbb cccc\n", 12) == "  aaaa bbbb\n  cccc\n");
  ::setenv("COLUMNS", "60", 1);
  CHECK(cli::helpWidth() == 60);
  ::setenv("COLUMNS", "10", 1);
  CHECK(cli::helpWidth() == 40);
  ::setenv("COLUMNS", "wide", 1);
  CHECK(cli::helpWidth() >= 40);  // not a number: the terminal's, or 80
  ::unsetenv("COLUMNS");
}

TEST_CASE("config file: values, comments, paths relative to the file, errors with file:line", "[cli]") {
  const fs::path d = scratch("config");
  const std::string path = (d / "run.toml").string();
  cli::ConfigKeys keys;
  keys.known = [](const std::string& k) { return k == "dt" || k == "lambda" || k == "out" || k == "name"; };
  keys.is_path = [](const std::string& k) { return k == "out"; };
  std::ofstream(path)
      << "\xEF\xBB\xBF# c\ndt = 0.002   # comment\nlambda = [1, 2, 3]\nout = \"a.csv\"\nname = \"x # y\"\n";
  const auto v = cli::readConfigFile(path, keys);
  CHECK(v.at("dt").text == "0.002");
  CHECK(v.at("dt").source.where() == path + ":2: field 'dt'");
  CHECK(v.at("lambda").text == "1, 2, 3");
  CHECK(v.at("out").text == (d / "a.csv").string());
  CHECK(v.at("name").text == "x # y");
  std::ofstream(path) << "out = -\n";
  CHECK(cli::readConfigFile(path, keys).at("out").text == "-");
  auto refused = [&](const std::string& text) {
    std::ofstream(path, std::ios::trunc) << text;
    return refusal([&] { cli::readConfigFile(path, keys); });
  };
  CHECK(refused("dt = 1\ndt = 2\n") == path + ":2: field 'dt': given twice (first on line 1)");
  CHECK(refused("speed = 3\n") ==
        path + ":1: field 'speed': unknown key (the keys are the long flags without '--'; see --help)");
  CHECK(refused("[s]\n") == path + ":1: sections are not supported; put every key at the top level");
  CHECK(refused("dt_x\n") == path + ":1: expected 'key = value' (got 'dt_x')");
  CHECK(refused("config = a\n") == path + ":1: field 'config': a config file cannot include another one");
  CHECK(refused("lambda = [1\n") == path + ":1: field 'lambda': missing closing ']'");
  CHECK(refused(std::string("dt = 1\0\n", 8)) ==
        path + ":1: binary data (a NUL byte); expected 'key = value'");
  CHECK(refusal([&] {
          cli::readConfigFile((d / "none.toml").string(), keys);
        }).rfind("--config: cannot read '" + (d / "none.toml").string() + "'", 0) == 0);
  CHECK(refusal([&] { cli::readConfigFile(d.string(), keys); }) ==
        "--config: '" + d.string() + "' is a directory");
}

namespace {

struct Settings {
  double dt_s = 0.001;
  int kind = 0;
  bool quiet = false;
};

cli::OptionTable<Settings> table() {
  cli::OptionTable<Settings> t;
  t.add(cli::numberOption<Settings>("dt", "S", cli::member(&Settings::dt_s), cli::Domain::positive())
            .summary("Step")
            .unit("s")
            .note("spec 7")
            .fields({"dt_s", "smc.dt_s"}));
  t.add(cli::choiceOption<Settings>("kind", cli::ChoiceTable<int>{{"a", 0}, {"b", 1}},
                                    cli::member(&Settings::kind))
            .summary("Kind"));
  t.add(cli::switchOption<Settings>("quiet", cli::member(&Settings::quiet))
            .summary("Quiet")
            .controllers({"b"}));
  return t;
}

}  // namespace

TEST_CASE("option table: defaults read from the struct, help, applies-to, fields", "[cli]") {
  const auto infos = table().infos(Settings{});
  REQUIRE(infos.size() == 3);
  CHECK(cli::optionHelp(infos[0]) == "Step [s], > 0. Default: 0.001 (spec 7)");
  CHECK(infos[1].metavar == "a|b");
  CHECK(cli::optionHelp(infos[2]) == "b only: Quiet.");
  Settings dflt;
  dflt.dt_s = 0.5;
  CHECK(table().infos(dflt)[0].default_text == "0.5");
  Settings s;
  table().apply({{"dt", flag("0.25", "dt")}, {"kind", flag("b", "kind")}}, s);
  CHECK((s.dt_s == 0.25 && s.kind == 1));
  const cli::RawValues quiet = {{"quiet", flag("true", "quiet")}};
  CHECK(refusal([&] { cli::checkApplies(infos, quiet, "a", "cvode"); }) ==
        "--quiet: does not apply to --controller a (only to b)");
  CHECK(refusal([&] { cli::checkApplies(infos, quiet, "b", "cvode"); }).empty());
  CHECK(cli::flagOfField(infos, "smc.dt_s") == "--dt");
  CHECK(cli::flagOfField(infos, "plant.rtol").empty());
  const std::string help = cli::helpText(cli::ProgramText{"p", "1", "does things", "", false}, infos, 40);
  std::istringstream lines(help);
  std::string line;
  while (std::getline(lines, line)) CHECK(line.size() <= 40);
  CHECK(help.find("--kind a|b") != std::string::npos);
}

TEST_CASE("atomic output: nothing at the destination until commit, an earlier file kept on failure",
          "[cli]") {
  const fs::path d = scratch("output");
  const fs::path dest = d / "out.csv";
  std::ofstream(dest) << "earlier\n";
  {
    cli::AtomicOutput out(dest.string(), "--out");
    const fs::path temp = out.temporaryPath();
    CHECK(temp.parent_path() == d);
    CHECK(temp.filename().string().rfind(".out.csv.", 0) == 0);
    out.write("new text\n");
    CHECK(slurp(dest) == "earlier\n");
    CHECK(fs::exists(temp));
    // Destroyed without commit: the temporary file goes, the earlier stays.
  }
  CHECK(slurp(dest) == "earlier\n");
  CHECK(std::distance(fs::directory_iterator(d), fs::directory_iterator()) == 1);
  {
    cli::AtomicOutput out(dest.string(), "--out");
    out.write("new text\n");
    out.commit();
    CHECK(out.temporaryPath().empty());
  }
  CHECK(slurp(dest) == "new text\n");
  CHECK(std::distance(fs::directory_iterator(d), fs::directory_iterator()) == 1);
  CHECK(refusal([&] { cli::AtomicOutput out(d.string(), "--out"); }) ==
        "--out: '" + d.string() + "' is a directory");
  CHECK(refusal([&] { cli::AtomicOutput out((d / "no" / "x.csv").string(), "--out"); }) ==
        "--out: folder '" + (d / "no").string() + "' does not exist");
  CHECK(refusal([&] { cli::AtomicOutput out("", "--out"); }) ==
        "--out: expected a file name (got an empty value)");
  CHECK(refusal([&] { cli::AtomicOutput out("/dev/null", "--out"); }) ==
        "--out: '/dev/null' exists and is not a regular file");
  // Temporary files of processes that no longer run (a SIGKILL) are
  // removed; a running process's is kept (pids stay below 2^22 on Linux).
  std::ofstream(d / ".out.csv.4194305.0.tmp") << "stale";
  const fs::path live = d / (".out.csv." + std::to_string(::getppid()) + ".0.tmp");
  std::ofstream(live) << "live";
  cli::AtomicOutput::removeStale(dest.string());
  CHECK_FALSE(fs::exists(d / ".out.csv.4194305.0.tmp"));
  CHECK(fs::exists(live));
  fs::remove(live);
  CHECK(slurp(dest) == "new text\n");
  cli::AtomicOutput to_stdout("-", "--out");
  CHECK(to_stdout.toStandardOutput());
  CHECK(to_stdout.temporaryPath().empty());
}

namespace {

struct RunLike {
  fingersmc::sim::ControllerOptions controller{};
};

cli::OptionTable<RunLike> controllerTable() {
  cli::OptionTable<RunLike> t;
  t.add(cli::controllerOption<RunLike>());
  cli::addControllerGainRows(t);
  return t;
}

}  // namespace

TEST_CASE("--controller and the gain options come from the controller registry", "[cli]") {
  const auto infos = controllerTable().infos(RunLike{});
  // Every tunable field of every registered controller, counted independently
  // of the generator: its key is an option that applies to that controller
  // and names its validate() field.
  std::size_t fields = 0;
  fingersmc::forEachType(fingersmc::ControllerTypes<double>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    using Traits = fingersmc::ControllerTraits<C>;
    fingersmc::forEachTunable<C>([&](const auto& f) {
      ++fields;
      const auto row =
          std::find_if(infos.begin(), infos.end(), [&](const cli::OptionInfo& o) { return o.key == f.key; });
      REQUIRE(row != infos.end());
      CHECK(std::find(row->controllers.begin(), row->controllers.end(), Traits::kName) !=
            row->controllers.end());
      CHECK(cli::flagOfField(infos, std::string(Traits::kField) + "." + f.field) ==
            "--" + std::string(f.key));
    });
    CHECK(infos[0].metavar.find(Traits::kName) != std::string::npos);
    CHECK(infos[0].summary.find(Traits::kSummary) != std::string::npos);
  });
  // lambda and gamma are shared by smc and smc-model: one row each.
  const auto lambda =
      std::find_if(infos.begin(), infos.end(), [](const cli::OptionInfo& o) { return o.key == "lambda"; });
  REQUIRE(lambda != infos.end());
  CHECK(lambda->controllers == std::vector<std::string>{"smc", "smc-model"});
  CHECK(infos.size() == 1 + fields - 2);
  // Defaults are the controllers' Options{}.
  CHECK(lambda->default_text == "50");
  RunLike r;
  controllerTable().apply({{"controller", flag("pid", "controller")},
                           {"pid-kp", flag("0.1,0.2,0.3", "pid-kp")},
                           {"pid-no-gravity-ff", flag("true", "pid-no-gravity-ff")}},
                          r);
  const auto* pid = std::get_if<fingersmc::PidController<double>::Options>(&r.controller);
  REQUIRE(pid != nullptr);
  CHECK(pid->kp_Nm_per_rad == fingersmc::JointVector<double>(0.1, 0.2, 0.3));
  CHECK_FALSE(pid->gravity_feedforward);
  // A gain of another controller is still parsed (a bad value is refused
  // first), then left to the "does not apply" check.
  RunLike s;
  CHECK(refusal([&] {
          controllerTable().apply({{"ctc-kp", flag("0", "ctc-kp")}}, s);
        }) == "--ctc-kp: value 1 must be positive (got 0)");
  CHECK(refusal([&] {
          controllerTable().apply({{"controller", flag("lqr", "controller")}}, s);
        }) == "--controller: expected one of smc, smc-model, ctc, pid (got 'lqr')");
}
