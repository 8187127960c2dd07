// Running the real aamopt binary from tests: its exit code, stdout and
// stderr, with a deadline for inputs that could make it hang (FIFOs,
// devices); temporary directories and whole-file helpers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aam::testing {

struct Outcome {
  int code = -1;          ///< exit code, or -1 when killed by a signal
  bool timed_out = false; ///< killed at the deadline (run's timeout)
  std::string out, err;

  std::vector<std::string> err_lines() const { return lines(err); }
  std::vector<std::string> out_lines() const { return lines(out); }
  static std::vector<std::string> lines(const std::string& s);
};

/// The aamopt binary of this build (beside the test binaries).
std::string aamopt();

/// Runs aamopt with `args`, capturing stdout and stderr. `env` entries
/// (`NAME=value`) replace or add to this process's environment. With
/// `timeout_ms` > 0 the process is killed after that long (timed_out).
Outcome run(const std::vector<std::string>& args, const std::vector<std::string>& env = {},
            int timeout_ms = -1);

/// "exit N", stdout and stderr, for failure messages.
std::string describe(const Outcome& r);

/// A fresh directory, removed with its contents at the end of the test.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

private:
  std::filesystem::path path_;
};

/// Writes `bytes` to `path` (a GoogleTest failure when it cannot).
void write_file(const std::string& path, const std::string& bytes);
/// The bytes of `path` ("" when it cannot be read).
std::string read_file(const std::string& path);

} // namespace aam::testing
