// SPDX-License-Identifier: BSD-3-Clause
// The reference trajectory: fingersmc::io's CSV reader and fit (their
// InputError becomes ValueError with the same one-line text), the fitted
// PolynomialReference and the ReferenceSample a controller steps on.
#include <nanobind/stl/string.h>

#include <string>

#include "arrays.hpp"
#include "bindings.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/reference.hpp"

namespace fingersmc::py {

namespace {

template <class F>
auto translatingInputError(F&& f) {
  try {
    return f();
  } catch (const io::InputError& e) {
    throw nb::value_error(e.what());
  }
}

template <class S>
void bindSample(nb::module_& m, const char* name) {
  nb::class_<ReferenceSample<S>>(m, name,
                                 "The reference at one sample: theta [rad], omega [rad/s], alpha [rad/s^2] "
                                 "(C++ fingersmc::ReferenceSample), each of shape (3,).")
      .def(
          "__init__",
          [](ReferenceSample<S>* self, ArrayLike theta, ArrayLike omega, ArrayLike alpha) {
            new (self) ReferenceSample<S>();
            self->theta = toFixedVector<S, kJoints>(theta, "theta", false);
            self->omega = toFixedVector<S, kJoints>(omega, "omega", false);
            self->alpha = toFixedVector<S, kJoints>(alpha, "alpha", false);
          },
          "theta"_a, "omega"_a, "alpha"_a,
          "A sample from reference angles [rad], rates [rad/s], accelerations [rad/s^2].")
      .def_prop_ro(
          "theta", [](const ReferenceSample<S>& r) { return toNumpy(r.theta); }, "Reference angles [rad].")
      .def_prop_ro(
          "omega", [](const ReferenceSample<S>& r) { return toNumpy(r.omega); }, "Reference rates [rad/s].")
      .def_prop_ro(
          "alpha", [](const ReferenceSample<S>& r) { return toNumpy(r.alpha); },
          "Reference accelerations [rad/s^2].");
}

/// theta, omega, alpha at the times t: (3,) each for a scalar t, (N, 3) for N times.
template <class S>
nb::object evaluateAt(const PolynomialReference<S>& p, ArrayLike t) {
  const InArray<S> times = toArray<S>(t, "t");
  const bool scalar = times.ndim() == 0 || !nb::hasattr(t, "__len__");
  if (times.ndim() > 1) throw nb::value_error("t: expected a number or a 1-d array of times [s]");
  const std::size_t n = times.size();
  std::unique_ptr<S[]> th(new S[n * kJoints]), om(new S[n * kJoints]), al(new S[n * kJoints]);
  {
    nb::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      const ReferenceSample<S> r = p.evaluate(times.data()[i]);
      storeRowMajor(r.theta, th.get() + i * kJoints);
      storeRowMajor(r.omega, om.get() + i * kJoints);
      storeRowMajor(r.alpha, al.get() + i * kJoints);
    }
  }
  const std::vector<std::size_t> shape =
      scalar ? std::vector<std::size_t>{kJoints} : std::vector<std::size_t>{n, kJoints};
  return nb::make_tuple(ownArray<S>(std::move(th), shape), ownArray<S>(std::move(om), shape),
                        ownArray<S>(std::move(al), shape));
}

template <class S>
void bindPolynomial(nb::module_& m, const char* name, const char* doc) {
  using P = PolynomialReference<S>;
  nb::class_<P> cls(m, name, doc);
  cls.def(
      "evaluate", [](const P& p, ArrayLike t) { return evaluateAt(p, t); }, "t"_a,
      "(theta [rad], omega [rad/s], alpha [rad/s^2]) at the times t [s]: (3,) arrays for a number, (N, 3) "
      "for "
      "N times. Outside [t_begin_s, t_end_s] the end value with zero derivatives.");
  cls.def(
      "sample", [](const P& p, double t) { return p.evaluate(static_cast<S>(t)); }, "t"_a,
      "The ReferenceSample at time t [s], for a controller's step().");
  cls.def_prop_ro(
      "order", [](const P& p) { return p.order; }, "Polynomial order.");
  cls.def_prop_ro(
      "t_begin_s", [](const P& p) { return static_cast<double>(p.t_begin_s); }, "First sample time [s].");
  cls.def_prop_ro(
      "t_end_s", [](const P& p) { return static_cast<double>(p.t_end_s); }, "Last sample time [s].");
  cls.def_prop_ro(
      "t_mid_s", [](const P& p) { return static_cast<double>(p.t_mid_s); }, "(t_begin + t_end) / 2 [s].");
  cls.def_prop_ro(
      "half_span_s", [](const P& p) { return static_cast<double>(p.half_span_s); },
      "(t_end - t_begin) / 2 [s].");
  cls.def_prop_ro(
      "coeffs",
      [](const P& p) {
        const std::size_t width = static_cast<std::size_t>(p.order) + 1;
        std::unique_ptr<S[]> c(new S[kJoints * width]);
        for (std::size_t i = 0; i < kJoints; ++i)
          for (std::size_t j = 0; j < width; ++j) c[i * width + j] = p.coeffs[i][j];
        return ownArray<S>(std::move(c), {kJoints, width});
      },
      "Coefficients [rad] per joint (rows) and power of the scaled time s = (t - t_mid_s) / half_span_s "
      "(columns 0..order).");
  if constexpr (std::is_same_v<S, double>) {
    cls.def(
        "cast_f32", [](const P& p) { return p.template cast<float>(); },
        "The same polynomial in float32 (C++ cast<float>()), whose evaluate() firmware runs.");
  }
}

void bindData(nb::module_& m) {
  using D = io::ReferenceData;
  nb::class_<D>(m, "ReferenceData",
                "Sampled reference angles in SI units (C++ fingersmc::io::ReferenceData): t_s [s] strictly "
                "increasing, theta_rad [rad] with one row (MCP, PIP, DIP) per sample.")
      .def(
          "__init__",
          [](D* self, ArrayLike t_s, ArrayLike theta_rad, const std::string& path) {
            const InArray<double> t = toArray<double>(t_s, "t_s");
            const Rows<double> th = toRows<double>(theta_rad, "theta_rad");
            if (t.ndim() != 1 || t.shape(0) != th.n || !th.batch)
              throw nb::value_error("theta_rad: expected shape (N, 3) with N the length of t_s");
            new (self) D();
            self->path = path;
            self->t_s.assign(t.data(), t.data() + t.shape(0));
            for (std::size_t i = 0; i < th.n; ++i)
              self->theta_rad.push_back(loadVector(th.data + i * kJoints));
          },
          "t_s"_a, "theta_rad"_a, "path"_a = "<arrays>",
          "Data from arrays: t_s (N,) [s], theta_rad (N, 3) [rad]; path names them in error messages.")
      .def_ro("path", &D::path, "Where the data came from (used in error messages).")
      .def_prop_ro(
          "t_s",
          [](const D& d) {
            std::unique_ptr<double[]> t(new double[d.t_s.size()]);
            std::copy(d.t_s.begin(), d.t_s.end(), t.get());
            return ownArray<double>(std::move(t), {d.t_s.size()});
          },
          "Sample times [s], shape (N,).")
      .def_prop_ro(
          "theta_rad",
          [](const D& d) {
            std::unique_ptr<double[]> th(new double[d.theta_rad.size() * kJoints]);
            for (std::size_t i = 0; i < d.theta_rad.size(); ++i)
              storeRowMajor(d.theta_rad[i], th.get() + i * kJoints);
            return ownArray<double>(std::move(th), {d.theta_rad.size(), kJoints});
          },
          "Joint angles [rad], shape (N, 3): MCP, PIP, DIP.");
  nb::class_<io::ReferenceFit>(m, "ReferenceFit", "A fitted reference and how well it fits.")
      .def_ro("polynomial", &io::ReferenceFit::polynomial,
              "The PolynomialReference (plain data, firmware-ready).")
      .def_prop_ro(
          "rms_residual_rad", [](const io::ReferenceFit& f) { return toNumpy(f.rms_residual_rad); },
          "Root mean square of (sample - fit) per joint [rad], shape (3,).");
}

}  // namespace

void bindReference(nb::module_& m) {
  bindSample<double>(m, "ReferenceSample");
  bindSample<float>(m, "ReferenceSampleF32");
  bindPolynomial<float>(
      m, "PolynomialReferenceF32",
      "The fitted reference in float32 (C++ PolynomialReference<float>), as firmware evaluates it.");
  bindPolynomial<double>(
      m, "PolynomialReference",
      "The fitted reference (C++ fingersmc::PolynomialReference<double>): one polynomial per joint "
      "in the scaled time s = (t - t_mid_s) / half_span_s on [t_begin_s, t_end_s].");
  bindData(m);
  m.def(
      "read_reference_csv",
      [](const std::string& path) {
        return translatingInputError([&] { return io::readReferenceCsv(path); });
      },
      "path"_a,
      "Reads reference CSV (C++ fingersmc::io::readReferenceCsv): columns t_s [s], mcp_deg, pip_deg, dip_deg "
      "[deg] by name in any order, extra columns ignored; CRLF, UTF-8 BOM, blank and # lines accepted. "
      "Returns "
      "ReferenceData in SI units (angles in rad). Bad input raises ValueError with the one-line "
      "'file:line: field 'x': ...' text of the C++ InputError.");
  m.def(
      "parse_reference_csv",
      [](const std::string& text, const std::string& name) {
        return translatingInputError([&] { return io::parseReferenceCsv(text, name); });
      },
      "text"_a, "name"_a = "<string>",
      "read_reference_csv() on CSV text; name stands for the file in error messages.");
  m.def(
      "fit_reference",
      [](const io::ReferenceData& data, int order) {
        return translatingInputError([&] { return io::fitReference(data, order); });
      },
      "data"_a, "order"_a = io::kDefaultFitOrder,
      "Least-squares fit of one polynomial of the given order (default 6, paper section 4) per joint in the "
      "scaled time (C++ fingersmc::io::fitReference). Returns a ReferenceFit; bad data or order raise "
      "ValueError.");
}

}  // namespace fingersmc::py
