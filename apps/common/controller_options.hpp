// SPDX-License-Identifier: BSD-3-Clause
// --controller and the controllers' gain options, generated from the
// library's controller registry (include/fingersmc/controllers.hpp): the
// choice lists every controller of ControllerTypes with its summary, and
// each tunable field becomes one option (one row per key: controllers that
// share a key, like lambda, share the row and its "only" list). A new
// controller in the registry needs no change here or in the programs.
#pragma once

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "fingersmc/controllers.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "option_table.hpp"

namespace fingersmc::cli {

/// The command-line name of the controller whose options `o` holds.
inline const char* controllerName(const sim::ControllerOptions& o) {
  return std::visit(
      [](const auto& own) {
        using C = typename ControllerForOptions<std::decay_t<decltype(own)>, ControllerTypes<double>>::type;
        return ControllerTraits<C>::kName;
      },
      o);
}

/// The controllers' names in registry order ("smc, smc-model, ...").
inline std::vector<std::string> controllerNames() {
  std::vector<std::string> names;
  forEachType(ControllerTypes<double>{},
              [&](auto tag) { names.emplace_back(ControllerTraits<typename decltype(tag)::type>::kName); });
  return names;
}

namespace detail {

inline std::string joinedNames(const std::vector<std::string>& names, const char* sep) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : sep) + n;
  return s;
}

inline Domain domainOf(FieldDomain d) {
  if (d == FieldDomain::positive) return Domain::positive();
  if (d == FieldDomain::non_negative) return Domain::nonNegative();
  return Domain::any();
}

/// "LAYER" for boundary-layer, "KP" for ctc-kp: the key's last word.
inline std::string metavarOf(const std::string& key) {
  std::string word = key.substr(key.rfind('-') + 1);
  for (char& c : word) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return word;
}

template <class Enum>
ChoiceTable<Enum> enumChoices() {
  ChoiceTable<Enum> table;
  for (const auto& e : EnumNames<Enum>::entries) table.push_back({e.name, e.value});
  return table;
}

/// How a field's text becomes its value, and how its default reads.
template <class Options, class V>
struct FieldForm;

template <class Options>
struct FieldForm<Options, JointVector<double>> {
  static std::string metavar(const std::string& key) {
    const std::string m = metavarOf(key);
    const std::string each = m.size() <= 3 ? m : m.substr(0, 1);  // LAMBDA|L1,L2,L3, KP|KP1,KP2,KP3
    return m + "|" + each + "1," + each + "2," + each + "3";
  }
  static JointVector<double> parse(const RawValue& r, FieldDomain d) {
    return parseJointList(r, domainOf(d));
  }
  static std::string text(const JointVector<double>& v) { return jointText(v); }
  static std::string example(const JointVector<double>& v) { return "[" + jointText(v) + "]"; }
  static std::vector<std::string> choices() { return {}; }
  static constexpr bool kPerJoint = true;
};

template <class Options>
struct FieldForm<Options, double> {
  static std::string metavar(const std::string& key) { return metavarOf(key); }
  static double parse(const RawValue& r, FieldDomain d) { return parseNumber(r, domainOf(d)); }
  static std::string text(double v) { return compactNumber(v); }
  static std::string example(double v) { return compactNumber(v); }
  static std::vector<std::string> choices() { return {}; }
  static constexpr bool kPerJoint = false;
};

template <class Options, class Enum>
struct EnumForm {
  static std::string metavar(const std::string&) { return choiceNames(enumChoices<Enum>(), "|"); }
  static Enum parse(const RawValue& r, FieldDomain) { return parseChoice(r, enumChoices<Enum>()); }
  static std::string text(Enum v) { return choiceName(enumChoices<Enum>(), v); }
  static std::string example(Enum v) { return text(v); }
  static std::vector<std::string> choices() {
    std::vector<std::string> names;
    for (const auto& c : enumChoices<Enum>()) names.emplace_back(c.first);
    return names;
  }
  static constexpr bool kPerJoint = false;
};
template <class Options, class V>
struct FieldForm : EnumForm<Options, V> {};

/// One controller's share of a gain row: sets the field when that
/// controller is the selected one.
template <class Target, class C, class V>
Option<Target> tunableRow(const TunableField<typename C::Options, V>& f) {
  using Options = typename C::Options;
  using Form = FieldForm<Options, V>;
  Option<Target> o;
  o.info.key = f.key;
  o.info.metavar = Form::metavar(f.key);
  o.info.summary = f.help;
  o.info.unit = f.unit;
  o.info.domain = domainOf(f.domain).help(o.info.metavar);
  if (Form::kPerJoint) o.info.detail = ", one for all joints or MCP,PIP,DIP";
  o.info.choices = Form::choices();
  const V dflt = Options{}.*f.member;
  o.show_default = [dflt](const Target&) { return Form::text(dflt); };
  o.show_example = [dflt](const Target&) { return Form::example(dflt); };
  o.apply = [f](const RawValue& r, Target& t) {
    const V v = Form::parse(r, f.domain);  // refused even where it does not apply
    if (auto* own = std::get_if<Options>(&t.controller)) own->*f.member = v;
  };
  return o;
}

template <class Target, class C>
Option<Target> tunableRow(const SwitchField<typename C::Options>& f) {
  using Options = typename C::Options;
  Option<Target> o;
  o.info.key = f.key;
  o.info.summary = f.help;
  o.show_example = [](const Target&) { return std::string("false"); };
  o.apply = [f](const RawValue& r, Target& t) {
    const bool given = parseBool(r);
    if (auto* own = std::get_if<Options>(&t.controller))
      own->*f.member = given ? f.value_when_given : !f.value_when_given;
  };
  return o;
}

}  // namespace detail

/// --controller NAME: the default options of that controller (its gains
/// then set by the gain rows, which come after it in the table).
template <class Target>
Option<Target> controllerOption() {
  Option<Target> o;
  o.info.key = "controller";
  o.info.metavar = detail::joinedNames(controllerNames(), "|");
  o.info.choices = controllerNames();
  o.info.group = Group::controller;
  std::string summary = "The controller in the loop";
  const char* sep = ": ";
  forEachType(ControllerTypes<double>{}, [&](auto tag) {
    using Traits = ControllerTraits<typename decltype(tag)::type>;
    summary += std::string(sep) + Traits::kName + ": " + Traits::kSummary;
    sep = "; ";
  });
  o.info.summary = summary;
  o.info.fields = {"controller"};
  o.apply = [](const RawValue& r, Target& t) {
    const std::string name = trimmed(r.text);
    bool found = false;
    forEachType(ControllerTypes<double>{}, [&](auto tag) {
      using C = typename decltype(tag)::type;
      if (!found && name == ControllerTraits<C>::kName) {
        t.controller.template emplace<typename C::Options>();
        found = true;
      }
    });
    if (!found) failChoice(r, detail::joinedNames(controllerNames(), ", "));
  };
  o.show_default = [](const Target& t) { return std::string(controllerName(t.controller)); };
  o.show_example = o.show_default;
  return o;
}

/// One row per tunable key of the registry's controllers, in registry order.
template <class Target>
void addControllerGainRows(OptionTable<Target>& table) {
  std::vector<Option<Target>> rows;
  forEachType(ControllerTypes<double>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    using Traits = ControllerTraits<C>;
    forEachTunable<C>([&](const auto& f) {
      Option<Target> mine = detail::tunableRow<Target, C>(f);
      const std::string field = std::string(Traits::kField) + "." + f.field;
      for (Option<Target>& row : rows) {
        if (row.info.key != mine.info.key) continue;
        // A key another controller has: the same row, applying to both.
        row.info.controllers.push_back(Traits::kName);
        row.info.fields.push_back(field);
        row.apply = [first = row.apply, second = mine.apply](const RawValue& r, Target& t) {
          first(r, t);
          second(r, t);
        };
        return;
      }
      mine.info.group = Group::controller;
      mine.info.controllers = {Traits::kName};
      mine.info.fields = {field};
      rows.push_back(std::move(mine));
    });
  });
  for (Option<Target>& row : rows) table.add(std::move(row));
}

}  // namespace fingersmc::cli
