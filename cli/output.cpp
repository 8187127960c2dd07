// Output path checks (see output.h).
#include "output.h"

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
  std::error_code ec;
  if (fs::is_directory(out, ec)) return Status::io(out + ": is a directory");
  fs::path parent = fs::path(out).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::exists(parent, ec))
    return Status::io(out + ": the directory " + parent.string() + " does not exist");
  if (!fs::is_directory(parent, ec)) return Status::io(out + ": " + parent.string() + " is not a directory");
  return Status::success();
}

} // namespace aam::cli
