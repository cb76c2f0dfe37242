// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: finger_sim's --config reader. The reader takes a path
// and its values are checked by finger_sim's option table, so each input
// is written to a file and parsed as `finger_sim --config FILE`. Any input
// must give options or a UsageError;
// any other exception, a crash or a sanitizer report is a finding.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "cli_options.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config_file: invariant broken: %s: %s\n", what, detail.c_str());
  std::abort();
}

// One file per fuzzing process, in memory when /dev/shm exists.
const std::string& scratchPath() {
  static const std::string path = [] {
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    return (dir / ("fingersmc-fuzz-config-" + std::to_string(::getpid()) + ".toml")).string();
  }();
  return path;
}

bool inDomain(double v, fingersmc::FieldDomain d) {
  if (!std::isfinite(v)) return false;
  if (d == fingersmc::FieldDomain::positive) return v > 0.0;
  if (d == fingersmc::FieldDomain::non_negative) return v >= 0.0;
  return true;
}

/// Every numeric gain of the selected controller within the domain its
/// registry entry declares (controllers.hpp).
bool gainsInDomain(const fingersmc::sim::ControllerOptions& controller) {
  return std::visit(
      [](const auto& own) {
        using Options = std::decay_t<decltype(own)>;
        using C = typename fingersmc::ControllerForOptions<Options, fingersmc::ControllerTypes<double>>::type;
        bool ok = true;
        fingersmc::forEachTunable<C>([&](const auto& f) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(f)>, fingersmc::SwitchField<Options>>) {
            using T = std::decay_t<decltype(own.*f.member)>;
            if constexpr (std::is_same_v<T, fingersmc::JointVector<double>>) {
              for (int i = 0; i < fingersmc::kJoints; ++i) ok = ok && inDomain((own.*f.member)(i), f.domain);
            } else if constexpr (std::is_same_v<T, double>) {
              ok = ok && inDomain(own.*f.member, f.domain);
            }
          }
        });
        return ok;
      },
      controller);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratchPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail("cannot write the scratch file", path);
  if (size > 0 && std::fwrite(data, 1, size, f) != size) fail("short write", path);
  std::fclose(f);

  const char* argv[] = {"finger_sim", "--config", path.c_str()};
  finger_sim::CliOptions options;
  try {
    const finger_sim::ParseOutcome outcome = finger_sim::parseCommandLine(3, argv, options);
    if (outcome != finger_sim::ParseOutcome::run) fail("a config file asked for --help or --version", "");
    // Accepted options are in their domains (the option table's checks).
    if (!(options.dt_s > 0.0) || !(options.duration_s > 0.0) || options.dt_s > options.duration_s)
      fail("accepted a bad dt or duration", "");
    if (!(options.duration_s / options.dt_s <= static_cast<double>(finger_sim::kMaxSamples)))
      fail("accepted a run over the sample limit", "");
    if (!gainsInDomain(options.controller)) fail("accepted a gain out of its domain", "");
    if (!(options.model_scale > 0.0) || !(options.fault_mu_Nm >= 0.0))
      fail("accepted a value out of its domain", "");
    if (options.fit_order < 0 || options.fit_order > 10) fail("accepted a bad fit order", "");
  } catch (const finger_sim::UsageError& e) {
    const std::string_view msg = e.what();
    // One line naming the place, so the user can find it: file:line or the flag.
    if (msg.find('\n') != std::string_view::npos) fail("UsageError spans several lines", e.what());
    if (msg.find(path) == std::string_view::npos && msg.substr(0, 2) != "--")
      fail("UsageError names neither the file nor a flag", e.what());
  }
  return 0;
}
