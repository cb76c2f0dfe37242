// SPDX-License-Identifier: BSD-3-Clause
// The options of a program, each described once: its OptionInfo (flag,
// metavariable, unit, domain, help, default, the library fields it sets,
// what it applies to) and how its value is parsed into the program's
// options struct. The builders below give the common forms; each takes the
// field as an accessor (member(&T::dt_s) or a lambda) so that the default
// shown by --help is read from a default-constructed struct, never retyped.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cli_text.hpp"
#include "option_info.hpp"
#include "value_parsers.hpp"

namespace fingersmc::cli {

/// The raw values of one run, by key.
using RawValues = std::map<std::string, RawValue>;

template <class Target>
struct Option {
  OptionInfo info;
  /// Parses a given value into the target; throws UsageError.
  std::function<void(const RawValue&, Target&)> apply;
  /// The default as --help prints it, from a default-constructed Target.
  std::function<std::string(const Target&)> show_default;
  /// The default in config-file syntax (all_keys.toml).
  std::function<std::string(const Target&)> show_example;

  Option&& summary(std::string s) && { return info.summary = std::move(s), std::move(*this); }
  Option&& unit(std::string s) && { return info.unit = std::move(s), std::move(*this); }
  Option&& detail(std::string s) && { return info.detail = std::move(s), std::move(*this); }
  Option&& note(std::string s) && { return info.default_note = std::move(s), std::move(*this); }
  Option&& group(Group g) && { return info.group = g, std::move(*this); }
  Option&& fields(std::vector<std::string> f) && { return info.fields = std::move(f), std::move(*this); }
  Option&& controllers(std::vector<std::string> c) && {
    return info.controllers = std::move(c), std::move(*this);
  }
  Option&& integrators(std::vector<std::string> i) && {
    return info.integrators = std::move(i), std::move(*this);
  }
  /// A default that is a description, not a value ("the shipped data").
  Option&& defaultText(std::string text) && {
    show_default = [text](const Target&) { return text; };
    return std::move(*this);
  }
  Option&& example(std::string text) && {
    show_example = [text](const Target&) { return text; };
    return std::move(*this);
  }
  Option&& noDefault() && { return show_default = nullptr, std::move(*this); }
};

/// An accessor for a data member: member(&T::dt_s)(t) is t.dt_s (const or not).
template <class M, class C>
auto member(M C::*m) {
  return [m](auto& t) -> auto& { return t.*m; };
}

/// compactNumber(v); "" for an empty optional.
inline std::string numberText(double v) { return compactNumber(v); }
inline std::string numberText(const std::optional<double>& v) { return v ? compactNumber(*v) : ""; }

/// "V" for a fixed value, else "MIN,MAX".
std::string rangeText(double min, double max);

/// The text of a joint vector: "50" when all three are equal, else "a,b,c".
std::string jointText(const JointVector<double>& v);

template <class Target>
class OptionTable {
 public:
  void add(Option<Target> o) { rows_.push_back(std::move(o)); }
  /// Appends every row of another table (a shared set).
  void append(const OptionTable& other) {
    for (const Option<Target>& o : other.rows_) rows_.push_back(o);
  }
  /// The row of a key, to adjust a shared row's text for one program.
  Option<Target>& at(const std::string& key) {
    for (Option<Target>& o : rows_) {
      if (o.info.key == key) return o;
    }
    throw std::logic_error("no option --" + key);
  }
  /// Every row's info with its default and example read from `defaults`.
  std::vector<OptionInfo> infos(const Target& defaults) const {
    std::vector<OptionInfo> out;
    for (const Option<Target>& o : rows_) {
      OptionInfo info = o.info;
      if (o.show_default) info.default_text = o.show_default(defaults);
      if (o.show_example) info.example = o.show_example(defaults);
      out.push_back(std::move(info));
    }
    return out;
  }
  /// Parses every given value into `target`, in the table's order.
  void apply(const RawValues& values, Target& target) const {
    for (const Option<Target>& o : rows_) {
      const auto it = values.find(o.info.key);
      if (it != values.end()) o.apply(it->second, target);
    }
  }

 private:
  std::vector<Option<Target>> rows_;
};

// ---- the builders -----------------------------------------------------------

template <class Target, class Get>
Option<Target> numberOption(std::string key, std::string metavar, Get get, const Domain& d) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.domain = d.help(metavar);
  o.info.metavar = std::move(metavar);
  o.apply = [get, d](const RawValue& r, Target& t) { get(t) = parseNumber(r, d); };
  o.show_default = [get](const Target& t) { return numberText(get(t)); };
  o.show_example = o.show_default;
  return o;
}

/// One value for all joints or MCP,PIP,DIP.
template <class Target, class Get>
Option<Target> jointOption(std::string key, std::string metavar, Get get, const Domain& d) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.domain = d.help(metavar);
  o.info.metavar = std::move(metavar);
  o.info.detail = ", one for all joints or MCP,PIP,DIP";
  o.apply = [get, d](const RawValue& r, Target& t) { get(t) = parseJointList(r, d); };
  o.show_default = [get](const Target& t) { return jointText(get(t)); };
  o.show_example = [get](const Target& t) { return "[" + jointText(get(t)) + "]"; };
  return o;
}

/// A whole number in [lo, hi].
template <class Target, class Get, class Int>
Option<Target> wholeOption(std::string key, std::string metavar, Get get, Int lo, Int hi) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.metavar = std::move(metavar);
  o.info.domain = std::to_string(lo) + ".." + std::to_string(hi);
  o.apply = [get, lo, hi](const RawValue& r, Target& t) {
    using Field = std::remove_reference_t<decltype(get(t))>;
    if constexpr (std::is_unsigned_v<Int>) {
      get(t) = static_cast<Field>(parseWholeUnsigned(r, lo, hi));
    } else {
      get(t) = static_cast<Field>(parseWhole(r, lo, hi));
    }
  };
  o.show_default = [get](const Target& t) { return std::to_string(get(t)); };
  o.show_example = o.show_default;
  return o;
}

/// One of the names of a table.
template <class Target, class Get, class Enum>
Option<Target> choiceOption(std::string key, const ChoiceTable<Enum>& table, Get get) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.metavar = choiceNames(table, "|");
  for (const auto& c : table) o.info.choices.push_back(c.first);
  o.apply = [get, table](const RawValue& r, Target& t) { get(t) = parseChoice(r, table); };
  o.show_default = [get, table](const Target& t) { return std::string(choiceName(table, get(t))); };
  o.show_example = o.show_default;
  return o;
}

/// A flag without a value ("true" or "false" in a config file): sets the
/// field to true, or to false when `clears` (--no-fault clears fault_enabled).
template <class Target, class Get>
Option<Target> switchOption(std::string key, Get get, bool clears = false) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.apply = [get, clears](const RawValue& r, Target& t) { get(t) = parseBool(r) != clears; };
  o.show_example = [](const Target&) { return std::string("false"); };
  return o;
}

/// A file name (not empty).
template <class Target, class Get>
Option<Target> pathOption(std::string key, Get get) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.metavar = "PATH";
  o.info.is_path = true;
  o.apply = [get](const RawValue& r, Target& t) {
    if (trimmed(r.text).empty()) fail(r.source, "expected a file name (got an empty value)");
    get(t) = r.text;
  };
  o.show_default = [get](const Target& t) { return std::string(get(t)); };
  o.show_example = [get](const Target& t) { return "\"" + std::string(get(t)) + "\""; };
  return o;
}

/// A fixed value or a uniform range MIN,MAX.
template <class Target, class Get>
Option<Target> rangeOption(std::string key, std::string metavar, Get get, const Domain& d) {
  Option<Target> o;
  o.info.key = std::move(key);
  o.info.domain = d.help(metavar);
  o.info.metavar = std::move(metavar);
  o.apply = [get, d](const RawValue& r, Target& t) {
    const Range v = parseRange(r, d);
    get(t).min = v.min;
    get(t).max = v.max;
  };
  o.show_default = [get](const Target& t) { return rangeText(get(t).min, get(t).max); };
  o.show_example = [get](const Target& t) { return "\"" + rangeText(get(t).min, get(t).max) + "\""; };
  return o;
}

}  // namespace fingersmc::cli
