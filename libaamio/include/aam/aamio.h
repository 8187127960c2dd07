// aamio — read and write AAM files (text and binary encodings).
//
// The one header most users include. The model is in document.h, the
// diagnostics in diagnostics.h, questions about a document (boxes, UV
// layers, textures) in queries.h; the OpenMesh bridge and the other mesh
// formats are in openmesh.h and mesh_files.h (a separate library,
// aamio::interop, so the core needs no OpenMesh).
//
// Errors on input never throw and never abort: they come back as
// Diagnostics naming file, line and column. The library never prints.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>
#include <aam/queries.h>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#define AAMIO_VERSION_MAJOR 0
#define AAMIO_VERSION_MINOR 1
#define AAMIO_VERSION_PATCH 0

namespace aam {

struct ReadOptions {
  /// Name used in diagnostics (read_file fills it with the path).
  std::string file_name = "<memory>";
  /// Turn every warning (stray brace, unknown tag, wrapped group id, ...)
  /// into an error.
  bool strict = false;
};

struct ReadResult {
  /// Set when the input parsed without errors (warnings allowed).
  std::optional<Document> document;
  /// Warnings in file order, then at most one error (the reader stops at the
  /// first error: later messages would only be consequences of it). At most
  /// 100 warnings of one kind (one `expected` text) are kept; for a kind
  /// with more, one further warning at the first one not kept counts the
  /// rest (these come after the others), so a file of a million stray braces
  /// costs no more than a few hundred messages.
  std::vector<Diagnostic> diagnostics;

  bool ok() const { return document.has_value(); }
  /// The error, or nullptr when ok().
  const Diagnostic* error() const;
};

/// Parses an AAM file held in memory. The encoding (text or `BINARY`) and the
/// line-end style are detected from the first line.
///
/// Every count is checked against the bytes left before anything is
/// allocated for it, and every index against the list it addresses, so no
/// input can make the reader allocate more than a small multiple of its size.
/// Cost: one pass; about 3x the input size in memory for the document.
ReadResult read_memory(std::string_view bytes, const ReadOptions& options = {});

/// Reads and parses a file. An unreadable file gives one error diagnostic
/// with line 0.
ReadResult read_file(const std::string& path, ReadOptions options = {});

struct WriteOptions {
  Encoding encoding = Encoding::Text;
  /// Text only; binary files always use LF (as the real exporters do).
  LineEnd line_end = LineEnd::CrLf;
  /// Decimals for every float. -1 (default): the shortest fixed-notation text
  /// that reads back to the identical float, never exponent notation.
  /// 4 gives the exporters' style; fewer than 9 may change values.
  /// Must be in -1..kMaxPrecision (write_file refuses others).
  int precision = -1;

  static constexpr int kMaxPrecision = 20;
};

/// Writes a document; the output is canonical (tabs, braces on their own
/// lines, tags in the exporters' order), so writing what was read from a
/// writer's output gives the same bytes.
///
/// Must: every index in the document must be in range (documents from
/// read_memory always are; check_document tells for others).
std::string write_string(const Document& doc, const WriteOptions& options = {});

/// Writes to a temporary file next to `path` and renames it into place, so a
/// failed or interrupted write never leaves a damaged file behind.
Status write_file(const Document& doc, const std::string& path, const WriteOptions& options = {});

/// Checks the invariants the writer relies on (indices in range, per-frame
/// vertex counts, texture streams sized like their groups, finite numbers,
/// no line breaks in names). Returns a message naming the first violation,
/// or "" when the document is sound.
std::string check_document(const Document& doc);

/// Reads a whole file into memory. Empty optional and `error` set on failure.
/// Only a regular file is read (after following symbolic links): a FIFO, a
/// device or a directory is refused at once, never waited on or read
/// without end.
std::optional<std::string> read_bytes(const std::string& path, std::string* error);

/// IoError naming `path` unless the file open as `fd` is a regular file.
Status check_regular_input(const std::string& path, int fd);

/// Where a write to `path` lands: `path` itself when it does not exist or is
/// a regular file; for a symbolic link, the file it points to (followed to
/// the end; a relative link against its own directory), so that the link is
/// kept and its target replaced. IoError naming `path` when the final file
/// exists and is not a regular file (a device, FIFO, socket or directory is
/// never replaced), or the link is dangling or loops.
Status resolve_output(const std::string& path, std::string* target);

/// Writes bytes through a temporary file in the same directory and an atomic
/// rename. The temporary is removed on failure. The rules of resolve_output
/// apply: a symbolic link is written through (the target is replaced, the
/// link kept), and a path that is not a regular file is refused.
Status write_bytes_atomic(const std::string& path, std::string_view bytes);

/// write_bytes_atomic in two halves, for outputs that must appear together
/// (the levels of an LOD chain): write every temporary first, then rename
/// them. write_temporary writes `bytes` to a new file next to `path`
/// (flushed to disk, with the permissions of `path` or rw-r--r--) and sets
/// `*temporary` to its name; on failure nothing is left behind.
Status write_temporary(const std::string& path, std::string_view bytes, std::string* temporary);
/// Renames a temporary from write_temporary onto `path`; removes it on failure.
Status rename_temporary(const std::string& temporary, const std::string& path);

/// Removes every temporary write_temporary made that is not renamed or
/// removed yet. Async-signal-safe (unlink only, no allocation): for a
/// program's SIGTERM or second-SIGINT handler, so that a killed run leaves
/// no `OUT.tmp-XXXXXX` behind. Best effort: up to 256 temporaries at once,
/// paths shorter than 4096 bytes.
void remove_live_temporaries() noexcept;

/// One file of write_files_atomic: its path and its bytes (which must stay
/// alive during the call).
struct FileToWrite {
  std::string path;
  std::string_view bytes;
};

/// Writes files that must appear together (the levels of an LOD chain):
/// every temporary first (write_temporary), then `proceed` is asked, when
/// given (false discards every temporary and returns Cancelled: a Ctrl-C
/// that arrived meanwhile), then each is renamed onto its path in order. A
/// failed write leaves none of the files, not the first few; no temporary
/// is ever left behind. `failed`, when not null, gets the index of the file
/// an I/O error concerns.
Status write_files_atomic(const std::vector<FileToWrite>& files, const std::function<bool()>& proceed = {},
                          size_t* failed = nullptr);

/// The file a texture name (as written after FN:) stands for, looked up
/// relative to `directory` (the AAM file's directory; "" = the current one),
/// or nothing when it does not exist. XVR runs on Windows, so names compare
/// without case (`TEXTURE.BMP` finds `texture.bmp`) and backslashes separate
/// directories; a name whose directory part does not resolve (`C:\maps\x.jpg`)
/// is also looked for as its bare file name in `directory`.
std::optional<std::string> find_texture(const std::string& directory, const std::string& name);

const char* header_tag(Header header);               ///< "AAM_MESH", ... ("" for None)
const char* animation_mode_name(AnimationMode mode); ///< "None", "Full", "Keyframe"
const char* encoding_name(Encoding encoding);        ///< "text", "binary"
const char* line_end_name(LineEnd line_end);         ///< "crlf", "lf", "cr"

} // namespace aam
