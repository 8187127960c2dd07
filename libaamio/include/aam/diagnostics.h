// aamio — diagnostics: what went wrong where, for people and for tools.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aam {

/// Note: information that never fails a check, even with --strict (a texture
/// file missing on disk). Warning: the file is readable but not as the format
/// says (stray brace, unknown tag). Error: the file cannot be read.
enum class Severity : uint8_t { Note, Warning, Error };

/// One message about an input file: file, line and column (both from 1),
/// what was expected and what was found.
///
/// For binary AAM files lines are counted by LF bytes, as a text editor
/// would, and the column is the byte offset in that line plus one.
struct Diagnostic {
  Severity severity = Severity::Error;
  std::string file;
  uint32_t line = 0;
  uint32_t column = 0;
  uint64_t offset = 0;  ///< byte offset in the file
  std::string expected; ///< e.g. "a vertex index below 8"
  std::string found;    ///< e.g. "12"
  std::string note;     ///< optional extra sentence

  /// "FILE:LINE:COL: error: expected X, found Y[; note]" — the compiler-style
  /// line that editors and CI logs understand.
  std::string format() const;
};

/// The outcome of an operation that can fail on bad input or I/O.
struct Status {
  enum class Code : uint8_t { Ok, InvalidInput, IoError, Unsupported, Cancelled };
  Code code = Code::Ok;
  std::string message; ///< one line, already including the file name

  bool ok() const { return code == Code::Ok; }
  static Status success() { return {}; }
  static Status invalid(std::string m) { return {Code::InvalidInput, std::move(m)}; }
  static Status io(std::string m) { return {Code::IoError, std::move(m)}; }
  static Status unsupported(std::string m) { return {Code::Unsupported, std::move(m)}; }
  static Status cancelled(std::string m) { return {Code::Cancelled, std::move(m)}; }
};

} // namespace aam
