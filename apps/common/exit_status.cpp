// SPDX-License-Identifier: BSD-3-Clause
#include "exit_status.hpp"

#include <cstdio>
#include <new>

#include "cli_text.hpp"
#include "fingersmc/io/input_error.hpp"
#include "usage_error.hpp"

namespace fingersmc::cli {

int reportFailure(const char* program, int status, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", program, printableLine(what).c_str());
  return status;
}

int exitStatus(const char* program, const std::function<int()>& body, const FailureClassifier& classify) {
  try {
    return body();
  } catch (const UsageError& e) {
    return reportFailure(program, 2, e.what());
  } catch (const io::InputError& e) {
    return reportFailure(program, 2, e.what());
  } catch (const std::bad_alloc&) {
    return reportFailure(program, 1, "out of memory");
  } catch (const std::exception& e) {
    if (classify) {
      if (const auto known = classify(e)) return reportFailure(program, known->first, known->second);
    }
    return reportFailure(program, 1, e.what());
  } catch (...) {
    return reportFailure(program, 1, "unknown error");
  }
}

}  // namespace fingersmc::cli
