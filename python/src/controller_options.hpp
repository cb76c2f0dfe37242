// SPDX-License-Identifier: BSD-3-Clause
// A controller's Options from Python keyword arguments, and back: the
// tunable fields come from ControllerTraits<C>::tunables() (controllers.hpp)
// by their C++ field names, the common ones (dt_s, model, safety and
// allocation limits) are shared by every controller. Nothing here names a
// particular controller.
#pragma once

#include <nanobind/nanobind.h>

#include <string>
#include <type_traits>
#include <vector>

#include "arrays.hpp"
#include "fingersmc/controllers.hpp"
#include "validation.hpp"

namespace fingersmc::py {

/// The common options: name, unit and what it is.
struct CommonOption {
  const char* field;
  const char* unit;
  const char* help;
};
inline constexpr CommonOption kCommonOptions[] = {
    {"dt_s", "s", "Sampling time"},
    {"model", "", "The model the controller believes in (a Params; may differ from the plant)"},
    {"max_abs_angle_rad", "rad", "A measured |theta_i| above this is rejected as a sensor fault"},
    {"max_abs_rate_rad_s", "rad/s", "A measured |omega_i| above this is rejected as a sensor fault"},
    {"max_abs_torque_Nm", "N m", "|u_i| is clamped to this (one value or three; inf: no limit)"},
    {"pretension_N", "N", "Least force on every tendon in the allocation"},
    {"max_flexor_N", "N", "Flexor force limits of the allocation (one value or three; inf: no limit)"},
    {"max_extensor_N", "N", "Extensor force limits of the allocation (one value or three; inf: no limit)"},
};

/// A number from v, or ValueError naming the option.
inline double toNumber(nb::handle v, const std::string& name) {
  double d = 0.0;
  if (!nb::try_cast(v, d, true))
    throw nb::value_error(
        (name + ": expected a number (got " + nb::cast<std::string>(nb::repr(v)) + ")").c_str());
  return d;
}

/// True or False from v, or ValueError naming the option.
inline bool toBool(nb::handle v, const std::string& name) {
  if (!nb::isinstance<nb::bool_>(v))
    throw nb::value_error(
        (name + ": expected True or False (got " + nb::cast<std::string>(nb::repr(v)) + ")").c_str());
  return nb::cast<bool>(v);
}

template <class S, class O>
void setTunable(O& o, const TunableField<O, JointVector<S>>& f, nb::handle v, const std::string& prefix) {
  o.*f.member = toFixedVector<S, kJoints>(v, prefix + f.field, true);
}

template <class O, class T>
void setTunable(O& o, const TunableField<O, T>& f, nb::handle v, const std::string& prefix) {
  if constexpr (std::is_enum_v<T>) {
    std::string names;
    if (nb::isinstance<nb::str>(v)) {
      const std::string given = nb::cast<std::string>(v);
      for (const auto& e : EnumNames<T>::entries) {
        if (given == e.name) {
          o.*f.member = e.value;
          return;
        }
      }
    }
    for (const auto& e : EnumNames<T>::entries) names += (names.empty() ? "" : ", ") + std::string(e.name);
    throw nb::value_error(
        (prefix + f.field + ": must be one of " + names + " (got " + nb::cast<std::string>(nb::repr(v)) + ")")
            .c_str());
  } else {
    o.*f.member = static_cast<T>(toNumber(v, prefix + f.field));
  }
}

template <class O>
void setTunable(O& o, const SwitchField<O>& f, nb::handle v, const std::string& prefix) {
  o.*f.member = toBool(v, prefix + f.field);
}

template <class S, class O>
nb::object getTunable(const O& o, const TunableField<O, JointVector<S>>& f) {
  return toNumpy(o.*f.member);
}
template <class O, class T>
nb::object getTunable(const O& o, const TunableField<O, T>& f) {
  if constexpr (std::is_enum_v<T>) {
    for (const auto& e : EnumNames<T>::entries)
      if (e.value == o.*f.member) return nb::str(e.name);
    return nb::none();
  } else {
    return nb::float_(static_cast<double>(o.*f.member));
  }
}
template <class O>
nb::object getTunable(const O& o, const SwitchField<O>& f) {
  return nb::bool_(o.*f.member);
}

/// Sets the common option `name` from v; false when there is none of that name.
template <class S, class O>
bool setCommon(O& o, const std::string& name, nb::handle v, const std::string& prefix) {
  const auto scalar = [&]() { return static_cast<S>(toNumber(v, prefix + name)); };
  if (name == "dt_s") {
    o.dt_s = scalar();
  } else if (name == "model") {
    if (!nb::isinstance<Params<double>>(v))
      throw nb::value_error(
          (prefix + name + ": expected a Params (got " + nb::cast<std::string>(nb::repr(v)) + ")").c_str());
    o.model = nb::cast<const Params<double>&>(v).template cast<S>();
  } else if (name == "max_abs_angle_rad") {
    o.safety.max_abs_angle_rad = scalar();
  } else if (name == "max_abs_rate_rad_s") {
    o.safety.max_abs_rate_rad_s = scalar();
  } else if (name == "max_abs_torque_Nm") {
    o.safety.max_abs_torque_Nm = toFixedVector<S, kJoints>(v, prefix + name, true);
  } else if (name == "pretension_N") {
    o.allocation.pretension_N = scalar();
  } else if (name == "max_flexor_N") {
    o.allocation.max_flexor_N = toFixedVector<S, kJoints>(v, prefix + name, true);
  } else if (name == "max_extensor_N") {
    o.allocation.max_extensor_N = toFixedVector<S, kJoints>(v, prefix + name, true);
  } else {
    return false;
  }
  return true;
}

/// The common options of o by name.
template <class O>
void getCommon(const O& o, nb::dict& d) {
  d["dt_s"] = static_cast<double>(o.dt_s);
  d["model"] = nb::cast(o.model.template cast<double>());
  d["max_abs_angle_rad"] = static_cast<double>(o.safety.max_abs_angle_rad);
  d["max_abs_rate_rad_s"] = static_cast<double>(o.safety.max_abs_rate_rad_s);
  d["max_abs_torque_Nm"] = toNumpy(o.safety.max_abs_torque_Nm);
  d["pretension_N"] = static_cast<double>(o.allocation.pretension_N);
  d["max_flexor_N"] = toNumpy(o.allocation.max_flexor_N);
  d["max_extensor_N"] = toNumpy(o.allocation.max_extensor_N);
}

/// Options of controller C from keyword arguments (the library's defaults
/// for the others). An unknown name raises TypeError; a value of the wrong
/// shape or an option that does not validate raises ValueError naming it
/// as "smc.lambda_per_s[1]".
template <class C>
typename C::Options optionsFromKwargs(const nb::kwargs& kwargs) {
  using O = typename C::Options;
  using S = typename std::remove_reference_t<decltype(O{}.dt_s)>;
  const std::string prefix = std::string(ControllerTraits<C>::kField) + ".";
  O o{};
  for (auto [key, value] : kwargs) {
    const std::string name = nb::cast<std::string>(key);
    bool found = false;
    forEachTunable<C>([&](const auto& f) {
      if (!found && name == f.field) {
        setTunable(o, f, value, prefix);
        found = true;
      }
    });
    if (!found) found = setCommon<S>(o, name, value, prefix);
    if (!found) {
      std::string known;
      forEachTunable<C>([&](const auto& f) { known += std::string(known.empty() ? "" : ", ") + f.field; });
      for (const CommonOption& c : kCommonOptions) known += std::string(", ") + c.field;
      throw nb::type_error((std::string(ControllerTraits<C>::kName) + ": unexpected keyword argument '" +
                            name + "' (known: " + known + ")")
                               .c_str());
    }
  }
  raiseIfInvalid(C::validate(o), prefix);
  return o;
}

/// Every option of o by its keyword name.
template <class C>
nb::dict optionsToDict(const typename C::Options& o) {
  nb::dict d;
  forEachTunable<C>([&](const auto& f) { d[f.field] = getTunable(o, f); });
  getCommon(o, d);
  return d;
}

}  // namespace fingersmc::py
