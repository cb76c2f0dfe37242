// SPDX-License-Identifier: BSD-3-Clause
// The controllers of the library in one list, and what a command line, a
// binding or a log needs to know about each: its name, the prefix of its
// fields in validation messages, whether its sigma() is the sliding
// variable of spec 5, and its tunable fields (the gains a user sets).
// Everything that handles "any controller" (the scenario runner, the
// command lines, their help and summaries, the sweep, the tests'
// instantiations) takes the set from here, so adding a controller is its
// header plus one entry in ControllerTypes and one ControllerTraits
// specialization below. Compile-time tables only: no heap, no RTTI, usable
// in firmware.
#pragma once

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/sliding_mode.hpp"

namespace fingersmc {

/// A list of types (the controllers), to be expanded or iterated.
template <class... Ts>
struct TypeList {
  static constexpr std::size_t size = sizeof...(Ts);
};

/// Calls f(Tag{}) with Tag = std::type_identity-like wrapper for each type
/// of the list, in order.
template <class T>
struct TypeTag {
  using type = T;
};
template <class... Ts, class F>
constexpr void forEachType(TypeList<Ts...>, F&& f) {
  (f(TypeTag<Ts>{}), ...);
}

/// The values a tunable field may take.
enum class FieldDomain : std::uint8_t {
  any,           ///< every finite value
  positive,      ///< > 0 and finite
  non_negative,  ///< >= 0 and finite
};

/// A tunable field of a controller's Options: a JointVector (one value per
/// joint), a scalar, or an enumeration with a names table (EnumNames).
template <class Options, class T>
struct TunableField {
  const char* key;     ///< flag without "--" and config key; controllers that share a meaning share it
  const char* field;   ///< the member's name, as validate() reports it ("lambda_per_s")
  const char* symbol;  ///< how a summary labels it ("lambda", "Kp")
  T Options::*member;  ///< the field itself
  const char* unit;    ///< its SI unit, "" for none
  FieldDomain domain;  ///< what a command line accepts
  const char* help;    ///< what it is, one sentence (no default: that is read from Options{})
};

/// A boolean field that a flag sets to `value_when_given` (e.g.
/// --pid-no-gravity-ff sets gravity_feedforward to false).
template <class Options>
struct SwitchField {
  const char* key;
  const char* field;
  const char* symbol;
  bool Options::*member;
  bool value_when_given;
  const char* help;
};

/// The names of an enumeration's values, for tunable enum fields.
template <class Enum>
struct EnumNames;

template <>
struct EnumNames<FilterStart> {
  struct Entry {
    FilterStart value;
    const char* name;
  };
  static constexpr Entry entries[] = {{FilterStart::gravity, "gravity"}, {FilterStart::zero, "zero"}};
};

template <>
struct EnumNames<FilterDiscretization> {
  struct Entry {
    FilterDiscretization value;
    const char* name;
  };
  static constexpr Entry entries[] = {{FilterDiscretization::zero_order_hold, "zoh"},
                                      {FilterDiscretization::backward_euler, "backward-euler"}};
};

namespace detail {
/// Lambda and Gamma, the sliding surface and reaching gains that both
/// sliding-mode controllers have: the same keys, so one flag sets either.
template <class Options, class Scalar>
constexpr auto slidingSurfaceTunables() {
  return std::make_tuple(
      TunableField<Options, JointVector<Scalar>>{"lambda", "lambda_per_s", "lambda", &Options::lambda_per_s,
                                                 "1/s", FieldDomain::positive,
                                                 "Sliding-surface slopes Lambda (paper eq. 5)"},
      TunableField<Options, JointVector<Scalar>>{"gamma", "gamma_per_s", "gamma", &Options::gamma_per_s,
                                                 "1/s", FieldDomain::positive,
                                                 "Reaching gains Gamma (paper eq. 16)"});
}
}  // namespace detail

/// What the rest of the library knows of a controller (specialized below).
template <class Controller>
struct ControllerTraits;

template <class Scalar>
struct ControllerTraits<SlidingModeController<Scalar>> {
  using Options = typename SlidingModeController<Scalar>::Options;
  static constexpr const char* kName = "smc";   ///< command-line spelling
  static constexpr const char* kField = "smc";  ///< prefix of its fields in validation messages
  static constexpr const char* kSummary =
      "the paper's sliding-mode controller (paper eqs. 5, 15, 16; spec 5)";
  static constexpr bool kHasSlidingVariable = true;
  static constexpr auto tunables() {
    return std::tuple_cat(
        detail::slidingSurfaceTunables<Options, Scalar>(),
        std::make_tuple(
            TunableField<Options, Scalar>{"filter-tau", "filter_tau_s", "T", &Options::filter_tau_s, "s",
                                          FieldDomain::non_negative,
                                          "Time constant T of the equivalent-control filter, 0: no filtering "
                                          "(paper eq. 15)"},
            TunableField<Options, FilterStart>{
                "init-ueq", "filter_start", "filter start", &Options::filter_start, "", FieldDomain::any,
                "Start of the filter state u_eq_hat and u_-1: G(theta(0)) of the "
                "controller's model, or 0 (spec 7)"},
            TunableField<Options, FilterDiscretization>{
                "filter-discretization", "discretization", "filter", &Options::discretization, "",
                FieldDomain::any,
                "Discretization of the equivalent-control filter: exact zero-order hold (spec 5) or backward "
                "Euler"}));
  }
};

template <class Scalar>
struct ControllerTraits<ModelSlidingModeController<Scalar>> {
  using Options = typename ModelSlidingModeController<Scalar>::Options;
  static constexpr const char* kName = "smc-model";
  static constexpr const char* kField = "smc_model";
  static constexpr const char* kSummary =
      "sliding mode with the equivalent control computed from the model (paper "
      "eqs. 12-14)";
  static constexpr bool kHasSlidingVariable = true;
  static constexpr auto tunables() {
    return std::tuple_cat(
        detail::slidingSurfaceTunables<Options, Scalar>(),
        std::make_tuple(TunableField<Options, JointVector<Scalar>>{
            "boundary-layer", "boundary_layer_rad_s", "boundary layer", &Options::boundary_layer_rad_s,
            "rad/s", FieldDomain::positive, "Boundary-layer widths Phi on sigma (paper eq. 14)"}));
  }
};

template <class Scalar>
struct ControllerTraits<ComputedTorqueController<Scalar>> {
  using Options = typename ComputedTorqueController<Scalar>::Options;
  static constexpr const char* kName = "ctc";
  static constexpr const char* kField = "ctc";
  static constexpr const char* kSummary = "computed-torque control with a PD outer loop";
  static constexpr bool kHasSlidingVariable = false;
  static constexpr auto tunables() {
    return std::make_tuple(
        TunableField<Options, JointVector<Scalar>>{"ctc-kp", "kp_per_s2", "Kp", &Options::kp_per_s2, "1/s^2",
                                                   FieldDomain::positive,
                                                   "Stiffness Kp of the error dynamics"},
        TunableField<Options, JointVector<Scalar>>{"ctc-kd", "kd_per_s", "Kd", &Options::kd_per_s, "1/s",
                                                   FieldDomain::positive,
                                                   "Damping Kd of the error dynamics"});
  }
};

template <class Scalar>
struct ControllerTraits<PidController<Scalar>> {
  using Options = typename PidController<Scalar>::Options;
  static constexpr const char* kName = "pid";
  static constexpr const char* kField = "pid";
  static constexpr const char* kSummary = "independent-joint PID with gravity feed-forward";
  static constexpr bool kHasSlidingVariable = false;
  static constexpr auto tunables() {
    return std::make_tuple(
        TunableField<Options, JointVector<Scalar>>{"pid-kp", "kp_Nm_per_rad", "Kp", &Options::kp_Nm_per_rad,
                                                   "N m/rad", FieldDomain::non_negative,
                                                   "Proportional gains Kp"},
        TunableField<Options, JointVector<Scalar>>{"pid-ki", "ki_Nm_per_rad_s", "Ki",
                                                   &Options::ki_Nm_per_rad_s, "N m/(rad s)",
                                                   FieldDomain::non_negative, "Integral gains Ki"},
        TunableField<Options, JointVector<Scalar>>{"pid-kd", "kd_Nms_per_rad", "Kd", &Options::kd_Nms_per_rad,
                                                   "N m s/rad", FieldDomain::non_negative,
                                                   "Derivative gains Kd on the error rate"},
        TunableField<Options, JointVector<Scalar>>{
            "pid-integral-limit", "integral_limit_Nm", "I_max", &Options::integral_limit_Nm, "N m",
            FieldDomain::non_negative, "Bound on the integral torque |I_k| (anti-windup clamp)"},
        SwitchField<Options>{"pid-no-gravity-ff", "gravity_feedforward", "gravity feed-forward",
                             &Options::gravity_feedforward, false,
                             "No gravity feed-forward G(theta) of the controller's model"});
  }
};

/// Every controller of the library, in the order the command lines list
/// them; the first is the default.
template <class Scalar>
using ControllerTypes = TypeList<SlidingModeController<Scalar>, ModelSlidingModeController<Scalar>,
                                 ComputedTorqueController<Scalar>, PidController<Scalar>>;

/// The controller of a list whose Options type is O (void when none is).
template <class O, class List>
struct ControllerForOptions {
  using type = void;
};
template <class O, class C, class... Rest>
struct ControllerForOptions<O, TypeList<C, Rest...>> {
  using type = std::conditional_t<std::is_same_v<typename C::Options, O>, C,
                                  typename ControllerForOptions<O, TypeList<Rest...>>::type>;
};

/// The same controller in another scalar type (SlidingModeController<float>
/// for SlidingModeController<double>).
template <class C, class To>
struct RebindScalar;
template <template <class> class C, class From, class To>
struct RebindScalar<C<From>, To> {
  using type = C<To>;
};

/// Calls f(field) for each tunable field of controller C, in order.
template <class C, class F>
constexpr void forEachTunable(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, ControllerTraits<C>::tunables());
}

namespace detail {
template <class From, class To>
void castValue(const From& from, To& to) {
  if constexpr (std::is_floating_point_v<To>) {
    to = static_cast<To>(from);
  } else if constexpr (std::is_same_v<To, bool> || std::is_enum_v<To>) {
    to = from;
  } else {
    to = from.template cast<typename To::Scalar>();
  }
}

template <class C, class ToC, std::size_t... I>
void castTunables(const typename C::Options& from, typename ToC::Options& to, std::index_sequence<I...>) {
  const auto f = ControllerTraits<C>::tunables();
  const auto g = ControllerTraits<ToC>::tunables();
  (castValue(from.*(std::get<I>(f).member), to.*(std::get<I>(g).member)), ...);
}
}  // namespace detail

/// C's options in the scalar type To: the fields every controller has
/// (dt_s, model, safety, allocation) and its tunable fields, converted
/// value by value (rounding to nearest). A controller whose Options hold a
/// field that is neither must list it as tunable, or it keeps its default.
template <class To, class C>
typename RebindScalar<C, To>::type::Options castControllerOptions(const typename C::Options& from) {
  using ToC = typename RebindScalar<C, To>::type;
  typename ToC::Options to{};
  detail::castValue(from.dt_s, to.dt_s);
  to.model = from.model.template cast<To>();
  detail::castValue(from.safety.max_abs_angle_rad, to.safety.max_abs_angle_rad);
  detail::castValue(from.safety.max_abs_rate_rad_s, to.safety.max_abs_rate_rad_s);
  detail::castValue(from.safety.max_abs_torque_Nm, to.safety.max_abs_torque_Nm);
  detail::castValue(from.allocation.pretension_N, to.allocation.pretension_N);
  detail::castValue(from.allocation.max_flexor_N, to.allocation.max_flexor_N);
  detail::castValue(from.allocation.max_extensor_N, to.allocation.max_extensor_N);
  constexpr std::size_t n = std::tuple_size_v<decltype(ControllerTraits<C>::tunables())>;
  detail::castTunables<C, ToC>(from, to, std::make_index_sequence<n>{});
  return to;
}

}  // namespace fingersmc
