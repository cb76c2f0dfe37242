// SPDX-License-Identifier: BSD-3-Clause
#include "pil_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace fingersmc::pil::test {

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Get>
bool allSame(const char* program, const std::vector<LoopRow>& f, const std::vector<LoopRow>& h, Get get,
             const char* what) {
  for (std::size_t k = 0; k < f.size(); ++k) {
    const JointVector<double> a = get(f[k]), b = get(h[k]);
    for (int i = 0; i < kJoints; ++i) {
      if (!sameBits(a(i), b(i))) {
        std::printf("%s: %s differs at sample %zu, joint %d: firmware %.9g, host %.9g\n", program, what, k, i,
                    a(i), b(i));
        return false;
      }
    }
  }
  return true;
}

/// max over joints of (max_k |f - h| / max_k |h|).
template <class Get>
double relDiff(const std::vector<LoopRow>& f, const std::vector<LoopRow>& h, Get get) {
  double worst = 0;
  for (int i = 0; i < kJoints; ++i) {
    double d = 0, m = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      d = std::max(d, std::abs(get(f[k])(i) - get(h[k])(i)));
      m = std::max(m, std::abs(get(h[k])(i)));
    }
    if (!std::isfinite(d)) return d;
    worst = std::max(worst, m > 0 ? d / m : d);
  }
  return worst;
}

}  // namespace

bool compare(const char* program, const std::vector<LoopRow>& firmware, const std::vector<LoopRow>& host,
             bool exact, const char* what) {
  if (firmware.size() != host.size()) {
    std::printf("%s: %zu firmware samples, %zu host samples\n", program, firmware.size(), host.size());
    return false;
  }
  auto u = [](const LoopRow& r) { return r.out.u; };
  auto flexor = [](const LoopRow& r) { return r.out.forces.flexor; };
  auto extensor = [](const LoopRow& r) { return r.out.forces.extensor; };
  auto sigma = [](const LoopRow& r) { return r.out.sigma; };
  auto u_eq = [](const LoopRow& r) { return r.out.u_eq_hat; };
  auto theta = [](const LoopRow& r) { return r.x.theta; };
  auto omega = [](const LoopRow& r) { return r.x.omega; };
  if (exact) {
    const bool ok = allSame(program, firmware, host, u, "u") &&
                    allSame(program, firmware, host, flexor, "flexor force") &&
                    allSame(program, firmware, host, extensor, "extensor force") &&
                    allSame(program, firmware, host, sigma, "sigma") &&
                    allSame(program, firmware, host, u_eq, "u_eq_hat") &&
                    allSame(program, firmware, host, theta, "theta") &&
                    allSame(program, firmware, host, omega, "omega");
    if (ok) {
      std::printf("%s: u, forces, sigma, u_eq_hat and the trajectory are bit-equal to %s over %zu samples\n",
                  program, what, firmware.size());
    }
    return ok;
  }
  const double du = relDiff(firmware, host, u);
  const double df = std::max(relDiff(firmware, host, flexor), relDiff(firmware, host, extensor));
  const double de = relDiff(firmware, host, u_eq);
  double dtheta = 0, domega = 0, dsigma = 0;
  for (std::size_t k = 0; k < firmware.size(); ++k) {
    dtheta = std::max(dtheta, (firmware[k].x.theta - host[k].x.theta).cwiseAbs().maxCoeff());
    domega = std::max(domega, (firmware[k].x.omega - host[k].x.omega).cwiseAbs().maxCoeff());
    dsigma = std::max(dsigma, (firmware[k].out.sigma - host[k].out.sigma).cwiseAbs().maxCoeff());
  }
  std::printf(
      "%s: differences to the host: relative u %.2e, forces %.2e, u_eq_hat %.2e (tolerance %.0e); "
      "sigma %.2e rad/s (%.1e); theta %.2e rad (%.0e), omega %.2e rad/s (%.0e)\n",
      program, du, df, de, kOutputRelTolerance, dsigma, kSigmaTolerance_rad_s, dtheta, kAngleTolerance_rad,
      domega, kRateTolerance_rad_s);
  // d <= tol is false for a NaN: a NaN fails.
  const bool ok = du <= kOutputRelTolerance && df <= kOutputRelTolerance && de <= kOutputRelTolerance &&
                  dsigma <= kSigmaTolerance_rad_s && dtheta <= kAngleTolerance_rad &&
                  domega <= kRateTolerance_rad_s;
  if (!ok) std::printf("%s: the firmware's closed loop leaves the tolerance\n", program);
  return ok;
}

bool checkTicks(const std::vector<std::vector<LoopRow>>& runs) {
  const std::vector<LoopRow>& first = runs.front();
  std::uint32_t lo = 0xFFFFFFFFu, hi = 0;
  double sum = 0;
  for (const LoopRow& r : first) {
    lo = std::min(lo, r.out.step_ticks);
    hi = std::max(hi, r.out.step_ticks);
    sum += r.out.step_ticks;
  }
  std::printf("pil_loop: step SysTick counts min %u, mean %.2f, max %u\n", static_cast<unsigned>(lo),
              sum / static_cast<double>(first.size()), static_cast<unsigned>(hi));
  for (std::size_t run = 1; run < runs.size(); ++run) {
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (runs[run][k].out.step_ticks != first[k].out.step_ticks) {
        std::printf(
            "pil_loop: run %zu's step at sample %zu took %u SysTick counts, run 1's %u: not deterministic\n",
            run + 1, k, static_cast<unsigned>(runs[run][k].out.step_ticks),
            static_cast<unsigned>(first[k].out.step_ticks));
        return false;
      }
    }
  }
  if (runs.size() > 1)
    std::printf("pil_loop: the %zu runs gave the same SysTick count at every sample\n", runs.size());
  return true;
}

}  // namespace fingersmc::pil::test
