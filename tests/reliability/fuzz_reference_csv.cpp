// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the reference CSV reader and the polynomial fit.
// Any input must give either valid data or an InputError; any
// other exception, a crash, a sanitizer report or a broken invariant of the
// result is a finding (libFuzzer stops and saves the input).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_reference_csv: invariant broken: %s\n", what);
  std::abort();
}

// The error is one line for the user: a newline in it would break
// "one line naming file:line:field".
void checkMessage(const fingersmc::io::InputError& e) {
  const std::string_view msg = e.what();
  if (msg.find('\n') != std::string_view::npos) fail("InputError message spans several lines");
  if (msg.substr(0, 5) != "fuzz:") fail("InputError message does not start with the file name");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fingersmc::io;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ReferenceData ref;
  try {
    ref = parseReferenceCsv(text, "fuzz");
  } catch (const InputError& e) {
    checkMessage(e);
    return 0;
  }
  // Invariants of an accepted file (reference_csv.hpp): at least one row,
  // as many angle rows as times, all finite, times strictly increasing.
  if (ref.t_s.empty()) fail("accepted a file without data rows");
  if (ref.t_s.size() != ref.theta_rad.size()) fail("t_s and theta_rad differ in length");
  for (std::size_t k = 0; k < ref.t_s.size(); ++k) {
    if (!std::isfinite(ref.t_s[k]) || !ref.theta_rad[k].allFinite()) fail("accepted a non-finite value");
    if (k > 0 && !(ref.t_s[k] > ref.t_s[k - 1])) fail("accepted times that do not increase");
  }
  // The fit of what the reader accepted: an InputError or a polynomial; the
  // polynomial is evaluated inside and outside the fitted span, and must
  // not crash (its values may overflow for absurd data: that is the data).
  for (int order : {0, 1, fingersmc::io::kDefaultFitOrder}) {
    try {
      const ReferenceFit fit = fitReference(ref, order);
      const auto& p = fit.polynomial;
      if (p.order != order) fail("fit has another order than asked");
      if (!(p.half_span_s > 0.0)) fail("fit has a non-positive half span");
      volatile double sink = 0.0;
      for (double t : {p.t_begin_s - 1.0, p.t_begin_s, p.t_mid_s, p.t_end_s, p.t_end_s + 1.0}) {
        sink = sink + p.evaluate(t).theta(0);
      }
      (void)sink;
    } catch (const InputError& e) {
      checkMessage(e);
    }
  }
  return 0;
}
