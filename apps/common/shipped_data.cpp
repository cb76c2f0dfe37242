// SPDX-License-Identifier: BSD-3-Clause
#include "shipped_data.hpp"

#include <filesystem>
#include <system_error>

namespace fingersmc::cli {

std::string defaultReferencePath() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.parent_path().empty()) {
    const fs::path installed = exe.parent_path() / ".." / "share" / "fingersmc" / "index_finger_closing.csv";
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
#ifdef FINGERSMC_SOURCE_DATA_DIR
  const fs::path source = fs::path(FINGERSMC_SOURCE_DATA_DIR) / "index_finger_closing.csv";
  if (fs::is_regular_file(source, ec)) return source.string();
#endif
  return "";
}

}  // namespace fingersmc::cli
