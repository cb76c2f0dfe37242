// SPDX-License-Identifier: BSD-3-Clause
// The controller registry (controllers.hpp) against the controllers it
// describes: every name is unique and selects its own controller, and
// every tunable field's name is the one the controller's validate()
// reports, so that a command line maps a refused value back to its flag.
// The loops run over ControllerTypes: a new controller is checked here
// without a change to this file.
#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <type_traits>
#include <variant>

#include "fingersmc/controllers.hpp"
#include "fingersmc/sim/scenario.hpp"

using namespace fingersmc;

namespace {

/// The value that breaks a field of the given domain (nothing breaks `any`).
template <class T>
bool breakField(T& value, FieldDomain domain) {
  if (domain == FieldDomain::any) return false;
  if constexpr (std::is_floating_point_v<T>) {
    value = domain == FieldDomain::positive ? T(0) : T(-1);
  } else {
    using S = typename T::Scalar;
    value.setConstant(domain == FieldDomain::positive ? S(0) : S(-1));
  }
  return true;
}

// Helpers are function templates, not nested generic lambdas: GCC 12
// mis-resolves an outer lambda's type aliases inside an inner one.
template <class C>
void checkTunableNamesOf() {
  {
    using Options = typename C::Options;
    INFO("controller " << ControllerTraits<C>::kName);
    REQUIRE(C::validate(Options{}).ok());
    int broken = 0;
    forEachTunable<C>([&](const auto& f) {
      using Field = std::decay_t<decltype(f)>;
      if constexpr (!std::is_same_v<Field, SwitchField<Options>>) {
        using T = std::decay_t<decltype(Options{}.*f.member)>;
        if constexpr (std::is_floating_point_v<T> || !std::is_enum_v<T>) {
          Options o{};
          if (!breakField(o.*f.member, f.domain)) return;
          ++broken;
          const ValidationReport r = C::validate(o);
          INFO("field " << f.field << " (--" << f.key << ")");
          REQUIRE(!r.ok());
          CHECK(std::string(r[0].field) == f.field);
        }
      }
    });
    // Every controller has at least one gain a user can get wrong.
    CHECK(broken > 0);
  }
}

template <class Scalar>
void checkTunableNames() {
  forEachType(ControllerTypes<Scalar>{},
              [](auto tag) { checkTunableNamesOf<typename decltype(tag)::type>(); });
}

template <class C>
void checkScenarioPrefixOf() {
  using Options = typename C::Options;
  sim::ScenarioOptions o;
  Options own{};
  std::string expected;
  forEachTunable<C>([&](const auto& f) {
    using Field = std::decay_t<decltype(f)>;
    if constexpr (!std::is_same_v<Field, SwitchField<Options>>) {
      using T = std::decay_t<decltype(own.*f.member)>;
      if constexpr (!std::is_enum_v<T>) {
        if (expected.empty() && breakField(own.*f.member, f.domain))
          expected = std::string(ControllerTraits<C>::kField) + "." + f.field;
      }
    }
  });
  o.controller = own;
  const ValidationReport r = sim::ScenarioOptions::validate(o);
  INFO("controller " << ControllerTraits<C>::kName << ", expected " << expected);
  REQUIRE(!r.ok());
  bool found = false;
  for (int i = 0; i < r.size(); ++i) found = found || std::string(r[i].field) == expected;
  CHECK(found);
}

template <class C>
void checkEnumNamesOf() {
  using Options = typename C::Options;
  forEachTunable<C>([&](const auto& f) {
    using Field = std::decay_t<decltype(f)>;
    if constexpr (!std::is_same_v<Field, SwitchField<Options>>) {
      using T = std::decay_t<decltype(Options{}.*f.member)>;
      if constexpr (std::is_enum_v<T>) {
        int matches = 0;
        std::set<std::string> seen;
        for (const auto& e : EnumNames<T>::entries) {
          matches += e.value == Options{}.*f.member ? 1 : 0;
          CHECK(seen.insert(e.name).second);
        }
        CHECK(matches == 1);
      }
    }
  });
}

}  // namespace

TEST_CASE("controller names are unique and select their own controller") {
  const std::vector<std::string> names = sim::controllerNames();
  REQUIRE(names.size() == ControllerTypes<double>::size);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto o = sim::controllerOptionsNamed(names[i]);
    REQUIRE(o.has_value());
    CHECK(o->index() == i);
    CHECK(sim::controllerName(*o) == names[i]);
  }
  CHECK(!sim::controllerOptionsNamed("SMC").has_value());
  CHECK(!sim::controllerOptionsNamed("").has_value());
  // The default scenario runs the paper's controller.
  CHECK(std::string(sim::controllerName(sim::ScenarioOptions{}.controller)) == "smc");
}

TEST_CASE("each tunable field is reported by validate() under its registered name") {
  checkTunableNames<double>();
  checkTunableNames<float>();
}

TEST_CASE("a scenario reports a bad gain under the controller's field prefix") {
  forEachType(ControllerTypes<double>{},
              [](auto tag) { checkScenarioPrefixOf<typename decltype(tag)::type>(); });
}

TEST_CASE("enum fields have a name for every value they take by default") {
  forEachType(ControllerTypes<double>{}, [](auto tag) { checkEnumNamesOf<typename decltype(tag)::type>(); });
}

namespace {
/// Changes a field to a value other than its default (and representable in float).
template <class T>
void perturb(T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    v = !v;
  } else if constexpr (std::is_enum_v<T>) {
    for (const auto& e : EnumNames<T>::entries) {
      if (e.value != v) {
        v = e.value;
        break;
      }
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    v = v * T(1.5) + T(0.25);
  } else {
    v = v * 1.5 + T::Constant(0.25);
  }
}

template <class From, class To>
void checkCastValue(const From& want, const To& got, const char* field) {
  INFO("field " << field);
  if constexpr (std::is_floating_point_v<To>) {
    CHECK(got == static_cast<To>(want));
  } else if constexpr (std::is_same_v<To, bool> || std::is_enum_v<To>) {
    CHECK(got == want);
  } else {
    CHECK(got == want.template cast<typename To::Scalar>());
  }
}

template <class C, class F, std::size_t... I>
void checkCastFields(const typename C::Options& d, const typename F::Options& c, std::index_sequence<I...>) {
  const auto f = ControllerTraits<C>::tunables();
  const auto g = ControllerTraits<F>::tunables();
  (checkCastValue(d.*(std::get<I>(f).member), c.*(std::get<I>(g).member), std::get<I>(f).field), ...);
  const bool same_names = ((std::string(std::get<I>(f).field) == std::get<I>(g).field) && ...);
  CHECK(same_names);
}

template <class C>
void checkCastOf() {
  using Options = typename C::Options;
  using F = typename RebindScalar<C, float>::type;
  Options d{};
  d.dt_s = 0.0005;
  d.model.mass_kg *= 1.25;
  d.safety.max_abs_rate_rad_s = 123.0;
  d.allocation.pretension_N = 0.125;
  forEachTunable<C>([&](const auto& f) { perturb(d.*f.member); });
  const typename F::Options c = castControllerOptions<float, C>(d);
  INFO("controller " << ControllerTraits<C>::kName);
  CHECK(c.dt_s == static_cast<float>(d.dt_s));
  CHECK(c.model.mass_kg == d.model.mass_kg.template cast<float>());
  CHECK(c.safety.max_abs_rate_rad_s == 123.0f);
  CHECK(c.allocation.pretension_N == 0.125f);
  constexpr std::size_t n = std::tuple_size_v<decltype(ControllerTraits<C>::tunables())>;
  checkCastFields<C, F>(d, c, std::make_index_sequence<n>{});
}
}  // namespace

TEST_CASE("controller options convert to float field by field, tunable fields included") {
  forEachType(ControllerTypes<double>{}, [](auto tag) { checkCastOf<typename decltype(tag)::type>(); });
}
