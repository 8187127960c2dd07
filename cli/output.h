// Output path safety: never write over the input by accident, and fail
// early on a target that cannot be written. The writes themselves go through
// aam::write_bytes_atomic (a temporary in the same directory, renamed).
#pragma once

#include <aam/diagnostics.h>

#include <string>

namespace aam::cli {

/// True when `out` exists and is the same file as `in` (same inode, so
/// links and different spellings of one path count).
bool same_file(const std::string& in, const std::string& out);

/// Checks that `out` can be the target of an atomic write: it is a regular
/// file, absent, or a symbolic link to a regular file (written through, see
/// aam::resolve_output), and the directory it lands in exists. An I/O Status
/// otherwise, naming `out`.
Status check_output_path(const std::string& out);

} // namespace aam::cli
