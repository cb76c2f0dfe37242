// SPDX-License-Identifier: BSD-3-Clause
// Plant::advance() allocates nothing per sample (its N_Vectors and root
// memory are reused), also with the stick-slip root functions installed.
// Counted by interposing malloc/calloc/realloc over glibc's own entry
// points, which catches SUNDIALS' C allocations as well as operator new.
// Linux/glibc only, and not under the sanitizers (they own malloc).
#include <catch2/catch.hpp>
#include <cstddef>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
long g_allocations = 0;
}

extern "C" void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  ++g_allocations;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}

using namespace fingersmc;
using namespace fingersmc::sim;

TEST_CASE("Plant::advance allocates nothing per sample, sliding, stuck or fault-free") {
  // Every stepper: CVODE Adams and BDF, adaptive ERK, fixed-step ERK, ETD.
  const struct {
    Integrator integrator;
    CvodeMethod method;
    int fixed_steps;
  } steppers[] = {{Integrator::cvode, CvodeMethod::adams_functional, 0},
                  {Integrator::cvode, CvodeMethod::bdf_newton, 0},
                  {Integrator::erk, CvodeMethod::adams_functional, 0},
                  {Integrator::erk, CvodeMethod::adams_functional, 8},
                  {Integrator::etd, CvodeMethod::adams_functional, 0}};
  for (const auto& stepper : steppers) {
    PlantOptions po;
    po.integrator = stepper.integrator;
    po.cvode_method = stepper.method;
    po.erk_fixed_steps_per_sample = stepper.fixed_steps;
    po.fault.time_s = 0.005;
    po.fault.mu_Nm = 2e-2;  // the PIP sticks after the fault
    Plant plant(po);
    JointState<double> x;
    x.theta = JointVector<double>(0.3, 0.5, 0.4);
    plant.reset(x, 0.0);
    const JointVector<double> u = gravityVector(Model<double>(po.params), Trig<double>(x.theta)) +
                                  JointVector<double>(2e-4, 1e-4, 5e-5);
    // Warm up through the fault (root memory is allocated once, there).
    for (int k = 1; k <= 20; ++k) plant.advance(k * 1e-3, u);
    REQUIRE(plant.stuck());
    const long before = g_allocations;
    for (int k = 21; k <= 300; ++k) plant.advance(k * 1e-3, u);
    CHECK(g_allocations - before == 0);  // exactly none
    // The counter does count: constructing a plant allocates.
    const long c0 = g_allocations;
    { Plant other(po); }
    CHECK(g_allocations > c0);
  }
}
