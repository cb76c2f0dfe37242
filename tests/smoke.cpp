#include <catch2/catch.hpp>
#include <fingersmc/sliding_mode.hpp>
TEST_CASE("core headers compile and the mass matrix at rest is positive") {
  fingersmc::Model<double> m;
  const auto M = fingersmc::massMatrix(m, fingersmc::Trig<double>(fingersmc::JointVector<double>::Zero()));
  CHECK(M(0, 0) > 0.0);
}
