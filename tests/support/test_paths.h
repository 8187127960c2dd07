// Where the tests find their data: the repository's data/, the build
// directory (the aamopt binary), and the shared corpus outside the
// repository (real exporter files; tests skip when it is absent).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace aam::testing {

inline std::string source_dir() {
  return AAM_SOURCE_DIR;
}
inline std::string binary_dir() {
  return AAM_BINARY_DIR;
}
inline std::string data_dir() {
  return source_dir() + "/data";
}

/// The shared corpus: $AAM_SHARED_DIR, else the directory configured at
/// build time (../shared next to the checkout). Empty when it does not exist.
inline std::optional<std::string> shared_dir() {
  const char* env = std::getenv("AAM_SHARED_DIR");
  std::string dir = env && *env ? env : AAM_DEFAULT_SHARED_DIR;
  if (!std::filesystem::is_directory(dir + "/data")) return std::nullopt;
  return std::filesystem::weakly_canonical(dir).string();
}

/// The real AAM files of ../shared/data/aam-real, sorted; empty without it.
inline std::vector<std::string> real_files() {
  std::vector<std::string> files;
  auto dir = shared_dir();
  if (!dir || !std::filesystem::is_directory(*dir + "/data/aam-real")) return files;
  for (const auto& e : std::filesystem::directory_iterator(*dir + "/data/aam-real"))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

} // namespace aam::testing

/// Skips the current test with a clear reason when the shared corpus is absent.
#define AAM_REQUIRE_REAL_FILES()                                                                             \
  do {                                                                                                       \
    if (::aam::testing::real_files().empty())                                                                \
      GTEST_SKIP() << "the shared corpus (../shared/data/aam-real, or $AAM_SHARED_DIR) is absent; "          \
                      "these tests need the real exporter files";                                            \
  } while (0)
