// SPDX-License-Identifier: BSD-3-Clause
// The C++ side of the Python package's exactness tests (tests/python):
// prints, as JSON with every number in shortest round-trip form, the core's
// M, C, G, forward and inverse dynamics, energies, kinematics, tendon map,
// Appendix B forces and allocation at random states (double and float),
// the fit of the reference CSV, and every controller of ControllerTypes
// over a short closed loop (double and float). The Python tests feed the
// same inputs to fingersmc and compare bit for bit.
//
//   fingersmc_py_reference <reference.csv> [corpus.csv...] > reference.json
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

#include "fingersmc/controllers.hpp"
#include "fingersmc/fingersmc.hpp"
#include "fingersmc/io/reference_fit.hpp"

namespace {

using namespace fingersmc;

/// Appends JSON text; numbers in shortest round-trip form (floats are
/// printed as the double they convert to exactly), NaN and infinities as
/// Python's json module reads them.
class Json {
 public:
  std::string text;
  void raw(const char* s) { text += s; }
  void key(const char* k) {
    comma();
    text += '"';
    text += k;
    text += "\":";
    fresh_ = true;
  }
  void number(double v) {
    comma();
    if (std::isnan(v)) {
      text += "NaN";
    } else if (std::isinf(v)) {
      text += v > 0 ? "Infinity" : "-Infinity";
    } else {
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      text.append(buf, r.ptr);
    }
  }
  void string(const char* s) {
    comma();
    text += '"';
    for (const char* p = s; *p; ++p) {
      const unsigned char c = static_cast<unsigned char>(*p);
      if (c == '"' || c == '\\') {
        text += '\\';
        text += *p;
      } else if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        text += buf;
      } else {
        text += *p;
      }
    }
    text += '"';
  }
  void boolean(bool b) {
    comma();
    text += b ? "true" : "false";
  }
  template <class Derived>
  void array(const Eigen::MatrixBase<Derived>& m) {  // row-major, flat
    open('[');
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) number(static_cast<double>(m(r, c)));
    close(']');
  }
  void open(char c) {
    comma();
    text += c;
    fresh_ = true;
  }
  void close(char c) {
    text += c;
    fresh_ = false;
  }

 private:
  void comma() {
    if (!fresh_) text += ',';
    fresh_ = false;
  }
  bool fresh_ = true;
};

template <class S>
JointVector<S> cast(const JointVector<double>& v) {
  return v.cast<S>();
}

/// The model functions at one state, in scalar type S.
template <class S>
void modelCase(Json& j, const Model<S>& m, const JointVector<double>* in) {
  const JointVector<S> th = cast<S>(in[0]), om = cast<S>(in[1]), u = cast<S>(in[2]), tau = cast<S>(in[3]),
                       al = cast<S>(in[4]);
  const Trig<S> t(th);
  j.key("M"), j.array(massMatrix(m, RelativeTrig<S>(th)));
  j.key("C"), j.array(coriolisVector(m, RelativeTrig<S>(th), om));
  j.key("G"), j.array(gravityVector(m, t));
  j.key("fd"), j.array(forwardDynamics(m, th, om, u));
  j.key("fd_tau"), j.array(forwardDynamics(m, th, om, u, tau));
  j.key("id"), j.array(inverseDynamics(m, th, om, al));
  j.key("ke"), j.number(static_cast<double>(kineticEnergy(m, th, om)));
  j.key("pe"), j.number(static_cast<double>(potentialEnergy(m, th)));
  j.key("tip"), j.array(fingertipPosition(m, t));
  j.key("tip_jacobian"), j.array(fingertipJacobian(m, t));
  j.key("com1"), j.array(centreOfMass(m, t, 1));
  j.key("flexor_attachment2_jacobian"), j.array(flexorAttachmentJacobian(m, t, 2));
  const TendonMap<S> R = tendonMap(m, RelativeTrig<S>(th));
  j.key("R_flexor"), j.array(R.flexor);
  j.key("R_extensor"), j.array(R.extensor);
  j.key("appendix_b_flexor"), j.array(flexorForcesAppendixB(m.params(), th, u));
  j.key("appendix_b_extensor"), j.array(extensorForcesAppendixB(m.params(), th, u));
  TendonForces<S> f;
  AllocationOptions<S> o;
  o.pretension_N = S(0.05);
  o.max_flexor_N.setConstant(S(1.5));
  const Status status = allocateTendonForces(R, u, o, f);
  j.key("flexor"), j.array(f.flexor);
  j.key("extensor"), j.array(f.extensor);
  j.key("status"), j.string(toString(status));
}

void modelCases(Json& j) {
  std::mt19937_64 rng(2007);
  std::uniform_real_distribution<double> angle(-0.5, 1.6), rate(-10.0, 10.0), torque(-0.01, 0.01),
      accel(-200.0, 200.0);
  Params<double> p;
  p.mass_kg *= 1.1;  // not the defaults, so that the parameters are passed through
  p.gravity_mps2 = Vector2<double>(2.0, -9.5);
  j.key("params"), j.open('{');
  j.key("mass_kg"), j.array(p.mass_kg);
  j.key("gravity_mps2"), j.array(p.gravity_mps2);
  j.close('}');
  const Model<double> md(p);
  const Model<float> mf(p.cast<float>());
  j.key("states"), j.open('[');
  for (int k = 0; k < 40; ++k) {
    JointVector<double> in[5];
    for (int i = 0; i < kJoints; ++i) {
      in[0](i) = angle(rng), in[1](i) = rate(rng), in[2](i) = torque(rng), in[3](i) = 0.1 * torque(rng);
      in[4](i) = accel(rng);
    }
    j.open('{');
    j.key("theta"), j.array(in[0]);
    j.key("omega"), j.array(in[1]);
    j.key("u"), j.array(in[2]);
    j.key("tau_d"), j.array(in[3]);
    j.key("alpha"), j.array(in[4]);
    j.key("float64"), j.open('{'), modelCase(j, md, in), j.close('}');
    j.key("float32"), j.open('{'), modelCase(j, mf, in), j.close('}');
    j.close('}');
  }
  j.close(']');
}

/// The options of the "modified" run: every tunable off its default (the
/// Python side sets them by their field names, so a binding that mixes up
/// two fields differs), tighter limits so that clipping happens.
template <class C>
typename C::Options modifiedOptions(Json& j) {
  using O = typename C::Options;
  using S = std::remove_reference_t<decltype(O{}.dt_s)>;
  O o{};
  j.open('{');
  forEachTunable<C>([&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    if constexpr (std::is_same_v<F, SwitchField<O>>) {
      o.*f.member = f.value_when_given;
      j.key(f.field), j.boolean(o.*f.member);
    } else {
      using T = std::decay_t<decltype(o.*f.member)>;
      if constexpr (std::is_enum_v<T>) {
        const auto& last = EnumNames<T>::entries[std::size(EnumNames<T>::entries) - 1];
        o.*f.member = last.value;
        j.key(f.field), j.string(last.name);
      } else if constexpr (std::is_same_v<T, JointVector<S>>) {
        o.*f.member = (o.*f.member * S(1.25)).eval();
        j.key(f.field), j.array(o.*f.member);
      } else {
        o.*f.member = o.*f.member * S(1.25);
        j.key(f.field), j.number(static_cast<double>(o.*f.member));
      }
    }
  });
  o.safety.max_abs_torque_Nm = JointVector<S>(S(4e-3), S(1e-3), S(3e-4));
  o.allocation.pretension_N = S(0.05);
  o.allocation.max_flexor_N.setConstant(S(0.9));
  j.key("max_abs_torque_Nm"), j.array(o.safety.max_abs_torque_Nm);
  j.key("pretension_N"), j.number(static_cast<double>(o.allocation.pretension_N));
  j.key("max_flexor_N"), j.array(o.allocation.max_flexor_N);
  j.close('}');
  return o;
}

/// A closed loop of the controller on a double plant (semi-implicit Euler,
/// ten substeps per sample); a NaN measurement at step 60 exercises the
/// fault path. Every step's inputs and outputs are recorded.
template <class C>
void closedLoop(Json& j, const typename C::Options& o, const PolynomialReference<double>& ref) {
  using S = std::remove_reference_t<decltype(o.dt_s)>;
  const Model<double> plant{Params<double>{}};
  const PolynomialReference<S> r = ref.cast<S>();
  JointState<double> x;
  x.theta = ref.evaluate(0.0).theta + JointVector<double>(0.01, -0.02, 0.015);
  C c(o);
  c.reset(x.theta.cast<S>());
  j.key("theta0"), j.array(x.theta.cast<S>());
  j.key("steps"), j.open('[');
  for (int k = 0; k < 150; ++k) {
    JointState<S> meas{x.theta.cast<S>(), x.omega.cast<S>()};
    if (k == 60) meas.theta(1) = std::numeric_limits<S>::quiet_NaN();
    const ReferenceSample<S> rs = r.evaluate(static_cast<S>(k) * o.dt_s);
    TendonForces<S> f;
    const JointVector<S> u = c.step(meas, rs, f);
    j.open('{');
    j.key("theta"), j.array(meas.theta), j.key("omega"), j.array(meas.omega);
    j.key("theta_ref"), j.array(rs.theta), j.key("omega_ref"), j.array(rs.omega), j.key("alpha_ref"),
        j.array(rs.alpha);
    j.key("u"), j.array(u), j.key("flexor"), j.array(f.flexor), j.key("extensor"), j.array(f.extensor);
    j.key("sigma"), j.array(c.sigma()), j.key("u_eq_hat"), j.array(c.uEqHat());
    j.key("status"), j.string(toString(c.status())), j.key("allocation_status"),
        j.string(toString(c.allocationStatus()));
    j.key("fault"), j.boolean(c.fault()), j.key("fault_count"), j.number(c.faultCount());
    j.close('}');
    const double h = static_cast<double>(o.dt_s) / 10.0;
    for (int sub = 0; sub < 10; ++sub) {
      x.omega += h * forwardDynamics(plant, x.theta, x.omega, u.template cast<double>());
      x.theta += h * x.omega;
    }
  }
  j.close(']');
}

template <class S>
void controllerRuns(Json& j, const PolynomialReference<double>& ref) {
  forEachType(ControllerTypes<S>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    for (int modified = 0; modified < 2; ++modified) {
      j.open('{');
      j.key("name"), j.string(ControllerTraits<C>::kName);
      j.key("dtype"), j.string(std::is_same_v<S, float> ? "float32" : "float64");
      j.key("options");
      typename C::Options o{};
      if (modified) {
        o = modifiedOptions<C>(j);
      } else {
        j.open('{'), j.close('}');
      }
      closedLoop<C>(j, o, ref);
      j.close('}');
    }
  });
}

void fitCase(Json& j, const io::ReferenceFit& fit) {
  const PolynomialReference<double>& p = fit.polynomial;
  j.key("fit"), j.open('{');
  j.key("rms_residual_rad"), j.array(fit.rms_residual_rad);
  j.key("coeffs"), j.open('[');
  for (const auto& row : p.coeffs)
    for (int k = 0; k <= p.order; ++k) j.number(row[static_cast<std::size_t>(k)]);
  j.close(']');
  j.key("samples"), j.open('[');
  for (double t : {-0.1, 0.0, 0.123, 0.5, 0.777, p.t_end_s, 5.0}) {
    const ReferenceSample<double> r = p.evaluate(t);
    j.open('{'), j.key("t"), j.number(t), j.key("theta"), j.array(r.theta), j.key("omega"), j.array(r.omega);
    j.key("alpha"), j.array(r.alpha), j.close('}');
  }
  j.close(']');
  j.close('}');
}

/// What the reader makes of each file: its data, or the InputError text.
void csvCases(Json& j, int argc, char** argv) {
  j.key("csv"), j.open('[');
  for (int i = 2; i < argc; ++i) {
    j.open('{');
    j.key("path"), j.string(argv[i]);
    try {
      const io::ReferenceData d = io::readReferenceCsv(argv[i]);
      j.key("t_s"), j.open('[');
      for (double t : d.t_s) j.number(t);
      j.close(']');
      j.key("theta_rad"), j.open('[');
      for (const JointVector<double>& th : d.theta_rad) j.array(th);
      j.close(']');
    } catch (const io::InputError& e) {
      j.key("error"), j.string(e.what());
    }
    j.close('}');
  }
  j.close(']');
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fingersmc_py_reference <reference.csv> [corpus.csv...]\n");
    return 2;
  }
  try {
    const io::ReferenceFit fit = io::fitReference(io::readReferenceCsv(argv[1]));
    Json j;
    j.open('{');
    modelCases(j);
    fitCase(j, fit);
    j.key("controllers"), j.open('[');
    controllerRuns<double>(j, fit.polynomial);
    controllerRuns<float>(j, fit.polynomial);
    j.close(']');
    csvCases(j, argc, argv);
    j.close('}');
    std::fputs(j.text.c_str(), stdout);
    std::fputc('\n', stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fingersmc_py_reference: %s\n", e.what());
    return 1;
  }
}
