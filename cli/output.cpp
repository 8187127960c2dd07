// Output path checks (see output.h).
#include "output.h"

#include <aam/aamio.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace aam::cli {

bool same_file(const std::string& in, const std::string& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return false;
  bool same = fs::equivalent(in, out, ec);
  return !ec && same;
}

Status check_output_path(const std::string& out) {
  // The same rules as the write itself (resolve_output), so that a target
  // that cannot be written fails before any input is read.
  std::string target;
  if (Status s = resolve_output(out, &target); !s.ok()) return s;
  std::error_code ec;
  fs::path parent = fs::path(target).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::exists(parent, ec))
    return Status::io(out + ": the directory " + parent.string() + " does not exist");
  if (!fs::is_directory(parent, ec)) return Status::io(out + ": " + parent.string() + " is not a directory");
  return Status::success();
}

} // namespace aam::cli
