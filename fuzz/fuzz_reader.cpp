// libFuzzer target for the AAM reader, and a differential check of the
// library's promises (aamio.h, AAM.md "What this project promises").
//
// Any input must parse or fail cleanly: no crash, no sanitizer report, no
// hang, and no allocation out of proportion to the input (measured here with
// the sanitizer allocator's hooks, since libFuzzer's -malloc_limit_mb only
// sees single huge blocks, not a pile of medium ones). Diagnostics must be
// well formed and point where an independent count of lines says.
//
// When an input parses, the document must survive the writers:
//   - check_document() finds nothing (the writer's precondition);
//   - text (one of the line-end styles) -> read gives an equal document,
//     and writing that document again gives the same bytes;
//   - binary -> read gives an equal document, the same binary bytes again,
//     and the same text as the direct text write;
//   - fixed decimals (every precision the writer takes) still read back;
//   - strict mode agrees with the warnings of the tolerant mode.
// A broken promise prints what broke and aborts, which libFuzzer reports as
// a crash with the input saved.
#include <aam/aamio.h>

#include "allocation_tracking.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

// ---- allocation accounting -------------------------------------------------

// The reader promises "no input can make the reader allocate more than a
// small multiple of its size". A Material is several hundred bytes but can
// be written in 7 ("Mat# 0\n", brace missing), so legitimate documents reach
// about 150x with vector growth (measured); 256x plus a fixed allowance for
// small inputs separates that from runaway allocation. The allowance is
// small so that inputs of a few KB, which the fuzzer explores fastest,
// already trip it.
constexpr int64_t kPeakPerInputByte = 256;
// note: a ratio cannot tell runaway diagnostics from legitimate documents:
// a file of bare `Mat# N` lines (7 bytes for a ~700-byte Material, with
// vector growth) reaches about 150x, while one stored warning per stray
// brace cost about 200x before warnings were capped. The cap itself is
// checked in check_diagnostics: at most kMaxWarningsPerKind of each kind.
constexpr size_t kMaxWarningsPerKind = 100;
constexpr int64_t kPeakAllowance = 1 << 20;

// ---- reporting -------------------------------------------------------------

[[noreturn]] void broken(const char* promise, const std::string& detail) {
  // The detail may hold a whole written file; its start is enough to see
  // what went wrong, and the input is saved anyway.
  constexpr size_t kShown = 4096;
  std::fprintf(stderr, "\nfuzz_reader: broken promise: %s\n%.*s%s\n", promise,
               static_cast<int>(std::min(detail.size(), kShown)), detail.data(),
               detail.size() > kShown ? "\n[...]" : "");
  std::abort();
}

std::string diagnostics_text(const aam::ReadResult& r) {
  std::string s;
  for (const aam::Diagnostic& d : r.diagnostics)
    s += d.format() + "\n";
  return s;
}

// ---- diagnostics -------------------------------------------------------------

/// Whether the reader takes `bytes` as binary AAM: an optional UTF-8 BOM,
/// white space, then `BINARY` alone on its line. Binary files count lines
/// by LF only (diagnostics.h), so the reference locator must know.
bool is_binary(std::string_view bytes) {
  size_t i = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n'))
    ++i;
  if (bytes.compare(i, 6, "BINARY") != 0) return false;
  for (i += 6; i < bytes.size() && bytes[i] != '\n' && bytes[i] != '\r'; ++i)
    if (bytes[i] != ' ' && bytes[i] != '\t') return false;
  return true;
}

/// Line and column of offsets counted the plain way (diagnostics.h): LF,
/// CR LF and lone CR end lines in text, LF alone in binary. Independent of
/// the reader's own locator, which it checks.
class ReferenceLines {
public:
  ReferenceLines(std::string_view bytes, bool binary) {
    for (size_t i = 0; i < bytes.size(); ++i) {
      const bool cr_alone = bytes[i] == '\r' && !binary && (i + 1 == bytes.size() || bytes[i + 1] != '\n');
      if (bytes[i] == '\n' || cr_alone) starts_.push_back(i + 1);
    }
  }
  std::pair<uint32_t, uint32_t> at(size_t offset) const {
    // The last line start at or before `offset`.
    size_t line =
        static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.end(), offset) - starts_.begin());
    return {static_cast<uint32_t>(line), static_cast<uint32_t>(offset - starts_[line - 1] + 1)};
  }

private:
  std::vector<size_t> starts_{0};
};

/// Shape of the diagnostics: warnings in file order, then at most one error,
/// which is there exactly when no document is; every message formats and
/// names the line and column of its offset.
void check_diagnostics(const aam::ReadResult& r, std::string_view bytes, const char* what) {
  auto fail = [&](const char* promise) { broken(promise, std::string(what) + "\n" + diagnostics_text(r)); };
  std::optional<ReferenceLines> lines;
  if (!r.diagnostics.empty()) lines.emplace(bytes, is_binary(bytes));
  size_t errors = 0;
  uint64_t last_warning = 0;
  bool summaries = false;
  std::map<std::string, size_t> per_kind;
  for (size_t i = 0; i < r.diagnostics.size(); ++i) {
    const aam::Diagnostic& d = r.diagnostics[i];
    if (d.severity == aam::Severity::Error) {
      ++errors;
      if (i + 1 != r.diagnostics.size()) fail("the error comes last");
    } else if (d.note == "not listed one by one") {
      // A kind cut short: counted once, after the warnings listed.
      summaries = true;
      if (per_kind[d.expected] != kMaxWarningsPerKind) fail("a kind is cut short after 100 warnings");
    } else {
      if (summaries) fail("the counts of kinds cut short come after the warnings listed");
      if (d.offset < last_warning) fail("warnings in file order");
      last_warning = d.offset;
      if (++per_kind[d.expected] > kMaxWarningsPerKind) fail("at most 100 warnings of one kind are listed");
    }
    if (d.format().empty() || d.expected.empty()) fail("diagnostics say what was expected");
    if (d.offset > bytes.size()) fail("diagnostics point into the input");
    auto [line, column] = lines->at(static_cast<size_t>(d.offset));
    if (d.line != line || d.column != column)
      broken("diagnostics name the line and column of their offset",
             std::string(what) + ": " + d.format() + " at offset " + std::to_string(d.offset) +
                 ", expected " + std::to_string(line) + ":" + std::to_string(column));
  }
  if (errors > 1) fail("at most one error");
  if (r.ok() != (errors == 0) || r.ok() != (r.error() == nullptr))
    fail("ok() exactly when there is no error");
}

// ---- round trips -------------------------------------------------------------

/// Reads writer output, which must parse to `expected`.
aam::Document read_back(const std::string& bytes, const aam::Document& expected, const char* what) {
  aam::ReadResult r = aam::read_memory(bytes);
  check_diagnostics(r, bytes, what);
  if (!r.ok())
    broken(what, "the writer's output does not read back:\n" + diagnostics_text(r) + "---\n" + bytes);
  std::string diff = aam::first_difference(expected, *r.document);
  if (!diff.empty()) broken(what, "the document read back differs: " + diff);
  return std::move(*r.document);
}

void check_round_trips(const aam::Document& doc, size_t variant) {
  std::string problem = aam::check_document(doc);
  if (!problem.empty()) broken("documents from read_memory pass check_document", problem);

  // Text, in one of the three line-end styles (chosen by the input, so each
  // run is reproducible and costs one text round trip, not three).
  aam::WriteOptions text;
  text.line_end = static_cast<aam::LineEnd>(variant % 3);
  std::string t1 = aam::write_string(doc, text);
  aam::Document d1 = read_back(t1, doc, "text write -> read gives an equal document");
  if (aam::write_string(d1, text) != t1)
    broken("writing a parsed writer output again gives identical bytes", t1);

  aam::WriteOptions bin;
  bin.encoding = aam::Encoding::Binary;
  std::string b1 = aam::write_string(doc, bin);
  aam::Document d2 = read_back(b1, doc, "binary write -> read gives an equal document");
  if (d2.encoding != aam::Encoding::Binary) broken("binary output reads as binary", "");
  if (aam::write_string(d2, bin) != b1) broken("binary -> read -> binary gives identical bytes", "");
  if (aam::write_string(d2, text) != t1) broken("text -> binary -> text gives identical text", "");

  // Fixed decimals (4 is the exporters' style, 0 drops the point, 20 is
  // the most write_string takes; -FLT_MAX then fills the number buffer to
  // within 3 bytes) round values, so only the structure must survive.
  aam::WriteOptions fixed = text;
  fixed.precision = static_cast<int>(variant / 3 % (aam::WriteOptions::kMaxPrecision + 1));
  std::string f1 = aam::write_string(doc, fixed);
  aam::ReadResult rf = aam::read_memory(f1);
  if (!rf.ok()) broken("fixed-decimals output reads back", diagnostics_text(rf) + "---\n" + f1);
  if (rf.document->objects.size() != doc.objects.size() ||
      rf.document->triangle_count() != doc.triangle_count() ||
      rf.document->vertex_count() != doc.vertex_count() ||
      rf.document->materials.size() != doc.materials.size())
    broken("fixed-decimals output keeps the structure", f1);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  install_allocation_hooks();
  // libFuzzer never passes a null pointer, but callers may: an empty
  // std::string_view{} has data() == nullptr. Checked once per process.
  aam::ReadResult empty = aam::read_memory(std::string_view());
  check_diagnostics(empty, std::string_view(), "read_memory(std::string_view())");
  if (empty.ok()) broken("an empty input is an error", "");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);

  g_live = g_peak = 0;
  g_tracking = true;
  aam::ReadResult r = aam::read_memory(bytes);
  g_tracking = false;
  const int64_t limit = kPeakPerInputByte * static_cast<int64_t>(size) + kPeakAllowance;
  if (g_peak > limit)
    broken("the reader allocates a small multiple of its input",
           std::to_string(g_peak) + " bytes at peak for " + std::to_string(size) + " input bytes");
  check_diagnostics(r, bytes, "read_memory");

  // Strict mode turns each warning into an error where it is raised, so it
  // must stop at the tolerant read's first warning, and agree with it when
  // there was none.
  aam::ReadOptions strict;
  strict.strict = true;
  aam::ReadResult s = aam::read_memory(bytes, strict);
  check_diagnostics(s, bytes, "read_memory (strict)");
  const aam::Diagnostic* first = r.diagnostics.empty() ? nullptr : &r.diagnostics.front();
  if (first && first->severity == aam::Severity::Warning) {
    if (s.ok() || s.diagnostics.size() != 1 || s.diagnostics[0].offset != first->offset)
      broken("strict mode fails at the first warning",
             "tolerant:\n" + diagnostics_text(r) + "strict:\n" + diagnostics_text(s));
  } else if (r.ok() != s.ok()) {
    broken("strict mode agrees with a read without warnings",
           "tolerant:\n" + diagnostics_text(r) + "strict:\n" + diagnostics_text(s));
  } else if (!r.ok()) {
    if (s.diagnostics.back().offset != r.diagnostics.back().offset)
      broken("strict and tolerant reads fail at the same place",
             "tolerant:\n" + diagnostics_text(r) + "strict:\n" + diagnostics_text(s));
  } else {
    std::string diff = aam::first_difference(*r.document, *s.document);
    if (!diff.empty()) broken("strict and tolerant reads give the same document", diff);
  }

  if (r.ok()) check_round_trips(*r.document, size);
  return 0;
}
