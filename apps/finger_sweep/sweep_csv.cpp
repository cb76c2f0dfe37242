// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_csv.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace finger_sweep {
namespace {

namespace fs = std::filesystem;

// The temporary file to remove if SIGINT or SIGTERM ends the sweep (Ctrl-C
// on a long run): a fixed buffer, since a handler may only call
// async-signal-safe functions (unlink, _exit).
char g_temp_path[4096] = {0};

extern "C" void removeTempAndExit(int sig) {
  if (g_temp_path[0] != '\0') ::unlink(g_temp_path);
  ::_exit(128 + sig);
}

void put(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  s.append(buf, r.ptr);
  s += ',';
}
template <class Int>
void putInt(std::string& s, Int v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
  s += ',';
}
void put3(std::string& s, const fingersmc::JointVector<double>& v) {
  for (int i = 0; i < fingersmc::kJoints; ++i) put(s, v(i));
}
void names3(std::string& s, const char* stem) {
  for (int i = 1; i <= fingersmc::kJoints; ++i) s += std::string(stem) + "_" + std::to_string(i) + ",";
}

}  // namespace

std::string csvHeader() {
  std::string s = "run,run_seed,controller,";
  names3(s, "mass_scale");
  names3(s, "inertia_scale");
  names3(s, "length_scale");
  names3(s, "viscous_scale");
  s += "fault_mu_Nm,fault_time_s,angle_noise_std_rad,rate_noise_std_rad_s,angle_quantum_rad,delay,force_"
       "limit_N,"
       "status,";
  names3(s, "max_error_deg");
  names3(s, "rms_error_deg");
  names3(s, "max_error_after_fault_deg");
  names3(s, "peak_flexor_N");
  names3(s, "peak_extensor_N");
  s += "within_bounds,controller_faults,clipped_samples,steps,rhs_evals,error_test_failures,root_events,"
       "stick_events,slip_events,max_steps_in_sample";
  return s;
}

std::string csvRow(const SweepRow& row, const fingersmc::sim::ControllerOptions& controller) {
  std::string s;
  s.reserve(640);
  putInt(s, row.run);
  putInt(s, row.draw.run_seed);
  s += fingersmc::sim::controllerName(controller);
  s += ',';
  put3(s, row.draw.mass_scale);
  put3(s, row.draw.inertia_scale);
  put3(s, row.draw.length_scale);
  put3(s, row.draw.viscous_scale);
  put(s, row.draw.fault_mu_Nm);
  put(s, row.draw.fault_time_s);
  put(s, row.draw.angle_noise_std_rad);
  put(s, row.draw.rate_noise_std_rad_s);
  put(s, row.draw.angle_quantum_rad);
  putInt(s, row.draw.delay ? 1 : 0);
  put(s, row.draw.force_limit_N);
  s += row.status;
  s += ',';
  put3(s, row.summary.max_error_deg);
  put3(s, row.summary.rms_error_deg);
  put3(s, row.summary.max_error_after_fault_deg);
  put3(s, row.summary.peak_flexor_N);
  put3(s, row.summary.peak_extensor_N);
  putInt(s, row.within_bounds ? 1 : 0);
  putInt(s, row.controller_faults);
  putInt(s, row.clipped_samples);
  const fingersmc::sim::SolverStats& st = row.stats;
  for (long v : {st.steps, st.rhs_evals, st.error_test_failures, st.root_events, st.stick_events,
                 st.slip_events, st.max_steps_in_sample}) {
    putInt(s, v);
  }
  s.pop_back();  // the last comma
  return s;
}

bool digestCsvRow(const std::string& row, RowDigest& out) {
  // Column positions from the header, so that they follow any change.
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v(1);
    for (char c : csvHeader()) {
      if (c == ',') {
        v.emplace_back();
      } else {
        v.back() += c;
      }
    }
    return v;
  }();
  std::vector<std::string> f(1);
  for (char c : row) {
    if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  if (f.size() != names.size()) return false;
  auto field = [&](const std::string& name) -> const std::string& {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return f[i];
    }
    return f[0];  // not reached: every name asked for is in the header
  };
  out.ok = field("status") == "ok";
  out.within_bounds = field("within_bounds") == "1";
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    const std::string& t = field("max_error_deg_" + std::to_string(i + 1));
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() && t != "nan") return false;
    out.max_error_deg(i) = v;
  }
  return true;
}

AtomicOutputFile::~AtomicOutputFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temp_path_.c_str());
  }
  g_temp_path[0] = '\0';
}

void AtomicOutputFile::open(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) throw UsageError(what + ": '" + path + "' is a directory");
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) {
    throw UsageError(what + ": the folder '" + folder.string() + "' does not exist");
  }
  path_ = path;
  temp_path_ = path + ".tmp." + std::to_string(::getpid());
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) {
    const int err = errno;
    throw UsageError(what + ": cannot write in '" + folder.string() + "': " + std::strerror(err));
  }
  if (temp_path_.size() < sizeof g_temp_path) {
    std::memcpy(g_temp_path, temp_path_.c_str(), temp_path_.size() + 1);
    std::signal(SIGINT, removeTempAndExit);
    std::signal(SIGTERM, removeTempAndExit);
  }
}

void AtomicOutputFile::removeStale(const std::string& path) {
  const fs::path p(path);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string tail = name.substr(prefix.size());
    long pid = 0;
    const auto r = std::from_chars(tail.data(), tail.data() + tail.size(), pid);
    if (r.ec != std::errc() || r.ptr != tail.data() + tail.size() || pid <= 0 || pid == ::getpid()) continue;
    // kill(pid, 0) fails with ESRCH when no such process runs.
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

void AtomicOutputFile::append(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) == text.size()) return;
  const int err = errno;
  std::fclose(file_);
  file_ = nullptr;
  std::remove(temp_path_.c_str());
  g_temp_path[0] = '\0';
  throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(err));
}

void AtomicOutputFile::commit(const std::string& text) {
  const bool written = std::fwrite(text.data(), 1, text.size(), file_) == text.size();
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!written || !flushed || !closed) {
    std::remove(temp_path_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(err));
  }
  const bool renamed = std::rename(temp_path_.c_str(), path_.c_str()) == 0;
  g_temp_path[0] = '\0';  // nothing left to clean up on a signal
  if (!renamed) {
    const int rerr = errno;
    std::remove(temp_path_.c_str());
    throw std::runtime_error("cannot rename '" + temp_path_ + "' to '" + path_ + "': " + std::strerror(rerr));
  }
  // Best effort: a folder that cannot be opened or synced (some network
  // file systems) still has the file, only its durability is unknown.
  const fs::path p(path_);
  const std::string folder = p.has_parent_path() ? p.parent_path().string() : std::string(".");
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace finger_sweep
