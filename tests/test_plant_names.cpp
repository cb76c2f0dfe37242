// SPDX-License-Identifier: BSD-3-Clause
// The plant's option names and defaults (sim/plant.hpp): every
// enumerator's name round-trips through its one table, and each
// integrator default is the cheaper choice on the paper scenario
// (docs/performance.md, "Integrator settings: why the defaults").
#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <string>
#include <string_view>

#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "support/paper_reference.hpp"

namespace {

using namespace fingersmc::sim;

using fingersmc::test::paperReference;

}  // namespace

namespace {

// Each switch lists every enumerator with no default: -Wswitch (an error
// in this build) fails the compilation when an enumerator is added to the
// enum and not here, so the round-trip test below sees every one.
bool isEnumerator(Integrator v) {
  switch (v) {
    case Integrator::cvode:
    case Integrator::erk:
    case Integrator::etd:
      return true;
  }
  return false;
}
bool isEnumerator(CvodeMethod v) {
  switch (v) {
    case CvodeMethod::adams_functional:
    case CvodeMethod::bdf_newton:
      return true;
  }
  return false;
}
bool isEnumerator(FrictionModel v) {
  switch (v) {
    case FrictionModel::exact:
    case FrictionModel::tanh:
      return true;
  }
  return false;
}
bool isEnumerator(PipPhase v) {
  switch (v) {
    case PipPhase::no_fault:
    case PipPhase::sliding:
    case PipPhase::stuck:
      return true;
  }
  return false;
}

/// Every enumerator of Enum (all underlying values that isEnumerator()
/// accepts) is in the table once, its name round-trips through toString()
/// and parse(), and no two share a name.
template <class Enum, std::size_t N, class Parse>
void checkNames(const std::array<NamedValue<Enum>, N>& table, Parse parse) {
  std::size_t enumerators = 0;
  for (int raw = 0; raw <= 255; ++raw) {
    const Enum v = static_cast<Enum>(raw);
    if (!isEnumerator(v)) {
      CHECK(std::string(toString(v)) == "unknown");
      continue;
    }
    ++enumerators;
    INFO("enumerator " << raw);
    const char* name = toString(v);
    REQUIRE(nameIn(table, v) == name);
    const auto back = parse(std::string_view(name));
    REQUIRE(back.has_value());
    CHECK(*back == v);
  }
  CHECK(enumerators == table.size());
  for (std::size_t i = 0; i < table.size(); ++i)
    for (std::size_t j = i + 1; j < table.size(); ++j) CHECK(std::string(table[i].name) != table[j].name);
  // Only the exact name parses.
  CHECK_FALSE(parse(std::string_view("")).has_value());
  const std::string first = table[0].name;
  CHECK_FALSE(parse(std::string_view(first + " ")).has_value());
  CHECK_FALSE(parse(std::string_view(first).substr(0, first.size() - 1)).has_value());
  std::string upper = first;
  upper[0] = static_cast<char>(upper[0] - 'a' + 'A');
  CHECK_FALSE(parse(std::string_view(upper)).has_value());
}

}  // namespace

TEST_CASE("every enumerator's name round-trips through its one table") {
  checkNames(kIntegratorNames, parseIntegrator);
  checkNames(kCvodeMethodNames, parseCvodeMethod);
  checkNames(kFrictionModelNames, parseFrictionModel);
  checkNames(kPipPhaseNames, parsePipPhase);
  // The spellings the CLIs, summaries and config files already use.
  CHECK(std::string(toString(Integrator::cvode)) == "cvode");
  CHECK(std::string(toString(Integrator::erk)) == "erk");
  CHECK(std::string(toString(Integrator::etd)) == "etd");
  CHECK(std::string(toString(CvodeMethod::adams_functional)) == "adams_functional");
  CHECK(std::string(toString(CvodeMethod::bdf_newton)) == "bdf_newton");
  CHECK(std::string(toString(FrictionModel::exact)) == "exact");
  CHECK(std::string(toString(FrictionModel::tanh)) == "tanh");
  CHECK(std::string(toString(PipPhase::no_fault)) == "no_fault");
  CHECK(std::string(toString(PipPhase::sliding)) == "sliding");
  CHECK(std::string(toString(PipPhase::stuck)) == "stuck");
  // The tables are usable at compile time (a CLI can build its choices from them).
  static_assert(valueIn(kIntegratorNames, "erk") == Integrator::erk);
  static_assert(!valueIn(kFrictionModelNames, "coulomb").has_value());
}

TEST_CASE("the integrator defaults' reasons hold on the paper scenario") {
  // docs/performance.md, "Integrator settings: why the defaults": each
  // default is the cheaper choice on this scenario.
  const ScenarioOptions base = defaultScenario(paperReference());
  const ScenarioResult adams = runScenario(base);
  ScenarioOptions o = base;
  o.plant.cvode_method = CvodeMethod::bdf_newton;
  const ScenarioResult bdf = runScenario(o);
  CHECK(adams.stats.steps < bdf.stats.steps);
  CHECK(adams.stats.rhs_evals < bdf.stats.rhs_evals);
  o = base;
  o.plant.cvode_step_hint = true;
  const ScenarioResult cvode_hint = runScenario(o);
  CHECK(cvode_hint.stats.nonlinear_failures > 10 * (adams.stats.nonlinear_failures + 1));
  CHECK(cvode_hint.stats.rhs_evals > adams.stats.rhs_evals);
  o = base;
  o.plant.integrator = Integrator::erk;
  const ScenarioResult erk_hint = runScenario(o);
  o.plant.erk_step_hint = false;
  const ScenarioResult erk_cold = runScenario(o);
  CHECK(erk_hint.stats.steps < erk_cold.stats.steps);
}
