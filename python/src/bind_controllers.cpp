// SPDX-License-Identifier: BSD-3-Clause
// The controllers of ControllerTypes (controllers.hpp), bound by iterating
// the list: a controller added there appears here under the CamelCase of
// its command-line name ("smc-model" -> SmcModel; float32: SmcModelF32),
// with its tunable fields as keyword arguments.
#include <nanobind/stl/string.h>

#include <string>

#include "arrays.hpp"
#include "bindings.hpp"
#include "controller_options.hpp"
#include "fingersmc/controllers.hpp"

namespace fingersmc::py {

namespace {

/// "smc-model" -> "SmcModel".
std::string camelCase(const char* name) {
  std::string out;
  bool upper = true;
  for (const char* p = name; *p; ++p) {
    if (*p == '-' || *p == '_') {
      upper = true;
    } else {
      out += upper ? static_cast<char>(*p - ('a' <= *p && *p <= 'z' ? 'a' - 'A' : 0)) : *p;
      upper = false;
    }
  }
  return out;
}

template <class S>
std::string valueText(const JointVector<S>& v) {
  return "(" + formatNumber(static_cast<double>(v(0))) + ", " + formatNumber(static_cast<double>(v(1))) +
         ", " + formatNumber(static_cast<double>(v(2))) + ")";
}
template <class T>
std::string valueText(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    for (const auto& e : EnumNames<T>::entries)
      if (e.value == v) return std::string("'") + e.name + "'";
    return "?";
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "True" : "False";
  } else {
    return formatNumber(static_cast<double>(v));
  }
}

template <class O, class T>
std::string fieldDoc(const O& o, const TunableField<O, T>& f) {
  std::string unit = f.unit[0] ? std::string(" [") + f.unit + "]" : "";
  return std::string("    ") + f.field + unit + ": " + f.help + ". Default " + valueText(o.*f.member) + ".\n";
}
template <class O>
std::string fieldDoc(const O& o, const SwitchField<O>& f) {
  return std::string("    ") + f.field + ": " + (f.value_when_given ? "True" : "False") + " for: " + f.help +
         ". Default " + valueText(o.*f.member) + ".\n";
}

/// The class docstring: what it is, every keyword with unit and default.
template <class C>
std::string controllerDoc() {
  using Tr = ControllerTraits<C>;
  using O = typename C::Options;
  const O o{};
  std::string doc = std::string(Tr::kSummary) + " (finger_sim --controller " + Tr::kName + "; C++ " +
                    (sizeof(o.dt_s) == 4 ? "float" : "double") + ").\n\nKeyword options (C++ field names):\n";
  forEachTunable<C>([&](const auto& f) { doc += fieldDoc(o, f); });
  const std::string defaults[] = {formatNumber(static_cast<double>(o.dt_s)),
                                  "Params()",
                                  formatNumber(static_cast<double>(o.safety.max_abs_angle_rad)),
                                  formatNumber(static_cast<double>(o.safety.max_abs_rate_rad_s)),
                                  "inf",
                                  formatNumber(static_cast<double>(o.allocation.pretension_N)),
                                  "inf",
                                  "inf"};
  std::size_t i = 0;
  for (const CommonOption& c : kCommonOptions) {
    const std::string unit = c.unit[0] ? std::string(" [") + c.unit + "]" : "";
    doc += std::string("    ") + c.field + unit + ": " + c.help + ". Default " + defaults[i++] + ".\n";
  }
  if (!doc.empty() && 'a' <= doc[0] && doc[0] <= 'z') doc[0] = static_cast<char>(doc[0] - 'a' + 'A');
  doc += "\nAn option that does not validate raises ValueError naming it (\"" + std::string(Tr::kField) +
         ".dt_s: must be positive and finite (got 0)\"); an unknown keyword raises TypeError.";
  return doc;
}

template <class S>
ReferenceSample<S> sampleOf(ArrayLike theta_ref, ArrayLike omega_ref, ArrayLike alpha_ref) {
  ReferenceSample<S> r;
  r.theta = toFixedVector<S, kJoints>(theta_ref, "theta_ref", false);
  r.omega = toFixedVector<S, kJoints>(omega_ref, "omega_ref", false);
  r.alpha = toFixedVector<S, kJoints>(alpha_ref, "alpha_ref", false);
  return r;
}

template <class C, class S>
nb::object stepWith(C& c, ArrayLike theta, ArrayLike omega, const ReferenceSample<S>& ref, bool forces) {
  JointState<S> x;
  x.theta = toFixedVector<S, kJoints>(theta, "theta", false);
  x.omega = toFixedVector<S, kJoints>(omega, "omega", false);
  if (!forces) return toNumpy(c.step(x, ref));
  TendonForces<S> f;
  const JointVector<S> u = c.step(x, ref, f);
  return nb::make_tuple(toNumpy(u), toNumpy(f.flexor), toNumpy(f.extensor));
}

constexpr const char* kStepDoc =
    "One control sample: the measured joint angles theta [rad] and rates omega [rad/s] at t_k and the "
    "reference at t_k (theta_ref [rad], omega_ref [rad/s], alpha_ref [rad/s^2], or a ReferenceSample) in; "
    "the torque u_k [N m] to hold over [t_k, t_k+1) out, shape (3,). With forces=True it returns (u, "
    "flexor_N, extensor_N), the pull-only tendon forces [N] of u_k (allocation_status tells how they came "
    "out). A NaN, infinite or absurd input holds the previous output and raises fault.";

template <class C, class S>
void bindAccessors(nb::class_<C>& cls) {
  cls.def(
      "reset", [](C& c, ArrayLike theta0) { c.reset(toFixedVector<S, kJoints>(theta0, "theta0", false)); },
      "theta0"_a, "Starts a run at tick 0 from the measured initial angles theta0 [rad].");
  cls.def_prop_ro(
      "sigma", [](const C& c) { return toNumpy(c.sigma()); },
      "The error signal of the last step: sigma_k [rad/s] for the sliding-mode controllers, the PD "
      "acceleration [rad/s^2] for ctc, the feedback torque [N m] for pid.");
  cls.def_prop_ro(
      "u_eq_hat", [](const C& c) { return toNumpy(c.uEqHat()); },
      "The equivalent-control (or feed-forward) torque of the last step [N m].");
  cls.def_prop_ro(
      "u", [](const C& c) { return toNumpy(c.u()); }, "u_k of the last step [N m].");
  cls.def_prop_ro(
      "fault", [](const C& c) { return c.fault(); },
      "True when the last step faulted (bad input, invalid options).");
  cls.def_prop_ro(
      "fault_count", [](const C& c) { return c.faultCount(); }, "Number of faulted steps since reset().");
  cls.def_prop_ro(
      "status", [](const C& c) { return toString(c.status()); },
      "Status of the last step: 'ok', 'clipped' (torque limit), 'non_finite' (input rejected) or "
      "'invalid_argument'.");
  cls.def_prop_ro(
      "allocation_status", [](const C& c) { return toString(c.allocationStatus()); },
      "Status of the last tendon allocation (step with forces=True).");
  cls.def_prop_ro(
      "tick", [](const C& c) { return c.tick(); },
      "Number of steps since reset(): the sample index k of the next step.");
  cls.def_prop_ro(
      "options", [](const C& c) { return optionsToDict<C>(c.options()); },
      "Every option by its keyword name (a new dict): C(**c.options) is the same controller.");
  cls.def_prop_ro(
      "model", [](const C& c) { return c.model(); }, "The controller's model (a Model of its scalar type).");
  cls.def_prop_ro_static(
      "name", [](nb::handle) { return ControllerTraits<C>::kName; },
      "The command-line name (finger_sim --controller).");
  cls.def_prop_ro_static(
      "has_sliding_variable", [](nb::handle) { return ControllerTraits<C>::kHasSlidingVariable; },
      "True when sigma is the sliding variable of spec 5.");
}

template <class C, class S>
nb::object bindController(nb::module_& m, const std::string& suffix) {
  const std::string name = camelCase(ControllerTraits<C>::kName) + suffix;
  static const std::string doc = controllerDoc<C>();
  nb::class_<C> cls(m, name.c_str(), doc.c_str());
  cls.def(
      "__init__", [](C* self, nb::kwargs kwargs) { new (self) C(optionsFromKwargs<C>(kwargs)); },
      "A controller with the library's defaults, the options given by keyword replaced (see the class doc).");
  cls.def(
      "step",
      [](C& c, ArrayLike theta, ArrayLike omega, const ReferenceSample<S>& reference, bool forces) {
        return stepWith(c, theta, omega, reference, forces);
      },
      "theta"_a, "omega"_a, "reference"_a, nb::kw_only(), "forces"_a = false, kStepDoc);
  cls.def(
      "step",
      [](C& c, ArrayLike theta, ArrayLike omega, ArrayLike theta_ref, ArrayLike omega_ref,
         ArrayLike alpha_ref, bool forces) {
        return stepWith(c, theta, omega, sampleOf<S>(theta_ref, omega_ref, alpha_ref), forces);
      },
      "theta"_a, "omega"_a, "theta_ref"_a, "omega_ref"_a, "alpha_ref"_a, nb::kw_only(), "forces"_a = false,
      kStepDoc);
  bindAccessors<C, S>(cls);
  return cls;
}

template <class S>
nb::dict bindAll(nb::module_& m, const std::string& suffix) {
  nb::dict registry;
  forEachType(ControllerTypes<S>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    registry[ControllerTraits<C>::kName] = bindController<C, S>(m, suffix);
  });
  return registry;
}

}  // namespace

void bindControllers(nb::module_& m) {
  m.attr("CONTROLLERS") = bindAll<double>(m, "");
  m.attr("CONTROLLERS_F32") = bindAll<float>(m, "F32");
}

}  // namespace fingersmc::py
