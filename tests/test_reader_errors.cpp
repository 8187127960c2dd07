// One test per bad-input rule of the reader: the read fails (or, for a
// warning rule, succeeds with one warning), with exactly one error at the
// line and column where the problem is, saying what was expected and found.
//
// Inputs are small texts written inline. An '@' marks where the diagnostic
// must point (it is removed before reading; AAM text never contains '@').
// Binary inputs are assembled byte by byte, and their expected positions
// computed from the offsets as the Diagnostic documents them (lines counted
// by LF bytes, column = byte offset in the line + 1).
#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <vector>

// ---- the largest single allocation, to prove counts are checked first ------

namespace {
std::atomic<bool> g_tracking{false};
std::atomic<size_t> g_largest{0};

void* tracked_alloc(size_t n) {
  if (g_tracking.load(std::memory_order_relaxed)) {
    size_t cur = g_largest.load(std::memory_order_relaxed);
    while (n > cur && !g_largest.compare_exchange_weak(cur, n, std::memory_order_relaxed)) {
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
} // namespace

void* operator new(size_t n) {
  return tracked_alloc(n);
}
void* operator new[](size_t n) {
  return tracked_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
  std::free(p);
}
// The nothrow forms (std::stable_sort's buffer uses them) must come from the
// same allocator as the delete above.
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  try {
    return tracked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  try {
    return tracked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace aam {
namespace {

// ---- inputs -------------------------------------------------------------------

// A textured triangle: one material with a primary texture, 3 vertices,
// 3 texture vertices, one group with one triangle and one TI: line.
const std::string kBox = R"(AAM_MESH
MATERIALS
MatCount: 1
Mat# 0
{
	Name: Box
	Class: Standard
	Tx: Y
	{
		FN: box.png
	}
	TS: N
}
ENDMATERIALS
GEOMETRY SmGEnabled
NObj: 1
NFrames: 1
Animation_mode: None
Frame: 0
{
	Obj: 0 Box
	Par: -1
	{
	MatID: 0
	V_List: 3
		0.0 0.0 0.0
		1.0 0.0 0.0
		0.0 1.0 0.0
	TV_List: 3
		0.0 0.0
		1.0 0.0
		0.0 1.0
	I_List: 1 1
		NEWGROUP: 0
		I: 0 1 2 1
		TI: 0 1 2
		ENDGROUP
	}
}
ENDGEOMETRY
)";

// A multi-material with two sub-materials and an object with one group on each.
const std::string kMulti = R"(AAM_MESH
MATERIALS
MatCount: 1
Mat# 0
{
	Name: Multi
	Class: Multi
	NSubs: 2
	Sub 0
	{
		Name: A
		Class: Standard
	}
	Sub 1
	{
		Name: B
		Class: Standard
	}
}
ENDMATERIALS
GEOMETRY
NObj: 1
NFrames: 1
Animation_mode: None
Frame: 0
{
	Obj: 0 Two
	Par: -1
	{
	MatID: 0
	V_List: 3
		0.0 0.0 0.0
		1.0 0.0 0.0
		0.0 1.0 0.0
	TV_List: 0
	I_List: 2 2
		NEWGROUP: 0
		I: 0 1 2 0
		ENDGROUP
		NEWGROUP: 1
		I: 0 2 1 0
		ENDGROUP
	}
}
ENDGEOMETRY
)";

// A character bone with a transform and one PsSam track of 2 keys.
const std::string kCharacter = R"(AAM_CHARACTER
MATERIALS
MatCount: 0
ENDMATERIALS
GEOMETRY
NObj: 1
NFrames: 10
Animation_mode: Keyframe
Frame: 0
{
	Obj: 0 Bone
	Par: -1
	{
	Piv: 0.0 0.0 0.0 0.0 0.0 0.0 1.0
	Mir: 0
	TM: 1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0 1.0 1.0
	MatID: -1
	V_List: 3
		0.0 0.0 0.0
		1.0 0.0 0.0
		0.0 1.0 0.0
	TV_List: 0
	I_List: 1 1
		NEWGROUP: 0
		I: 0 1 2 0
		ENDGROUP
	Anim_Ctrl: Y
	PsSam: 2
		0 0.0 0.0 0.0
		10 1.0 0.0 0.0
	}
}
ENDGEOMETRY
)";

// A two-frame Full animation of one triangle.
const std::string kFull = R"(AAM_MESH_MULTIFRAME
MATERIALS
MatCount: 1
Mat# 0
{
	Name: M
	Class: Standard
}
ENDMATERIALS
GEOMETRY
NObj: 1
NFrames: 2
Animation_mode: Full
Frame: 0
{
	Obj: 0 Flag
	Par: -1
	{
	MatID: 0
	V_List: 3
		0.0 0.0 0.0
		1.0 0.0 0.0
		0.0 1.0 0.0
	TV_List: 0
	I_List: 1 1
		NEWGROUP: 0
		I: 0 1 2 0
		ENDGROUP
	}
}
Frame: 1
{
	Obj: 0 Flag
	Par: -1
	{
	MatID: 0
	V_List: 3
		0.0 0.0 1.0
		1.0 0.0 1.0
		0.0 1.0 1.0
	}
}
ENDGEOMETRY
)";

/// `text` with the first `from` replaced by `to`; fails the test when `from`
/// is not there.
std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the input has no '" << from << "'";
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

struct Marked {
  std::string text;
  uint32_t line = 0, column = 0;
};

/// Removes the '@' marker and gives its line and column (LF line ends).
Marked unmark(const std::string& with_marker) {
  Marked m;
  const size_t at = with_marker.find('@');
  if (at == std::string::npos || with_marker.find('@', at + 1) != std::string::npos) {
    ADD_FAILURE() << "the input needs exactly one '@' marker";
    return m;
  }
  m.text = with_marker.substr(0, at) + with_marker.substr(at + 1);
  m.line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < at; ++i)
    if (with_marker[i] == '\n') {
      ++m.line;
      line_start = i + 1;
    }
  m.column = static_cast<uint32_t>(at - line_start + 1);
  return m;
}

std::string all_diagnostics(const ReadResult& r) {
  std::string out;
  for (const Diagnostic& d : r.diagnostics)
    out += "\n  " + d.format();
  return out;
}

ReadOptions strict_options() {
  ReadOptions o;
  o.strict = true;
  return o;
}

/// Reads and returns the result, recording the largest single allocation.
ReadResult read_tracked(const std::string& bytes, size_t* largest, const ReadOptions& options = {}) {
  g_largest = 0;
  g_tracking = true;
  ReadResult r = read_memory(bytes, options);
  g_tracking = false;
  *largest = g_largest;
  return r;
}

/// The read fails with exactly one diagnostic, an error at the marker, whose
/// expected and found texts contain the gists.
void expect_error(const std::string& with_marker, const std::string& expected, const std::string& found,
                  const ReadOptions& options = {}) {
  const Marked m = unmark(with_marker);
  size_t largest = 0;
  ReadResult r = read_tracked(m.text, &largest, options);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  const Diagnostic& d = r.diagnostics[0];
  EXPECT_EQ(d.severity, Severity::Error);
  EXPECT_EQ(d.line, m.line) << d.format();
  EXPECT_EQ(d.column, m.column) << d.format();
  EXPECT_NE(d.expected.find(expected), std::string::npos)
      << "expected '" << expected << "' in: " << d.format();
  EXPECT_NE(d.found.find(found), std::string::npos) << "found '" << found << "' in: " << d.format();
  // Nothing in these small inputs justifies a large buffer.
  EXPECT_LT(largest, size_t(1) << 20) << "a count was trusted before it was checked";
}

#define EXPECT_READ_ERROR(...)                                                                               \
  do {                                                                                                       \
    SCOPED_TRACE("this input");                                                                              \
    expect_error(__VA_ARGS__);                                                                               \
  } while (0)

// ---- binary inputs ----------------------------------------------------------------

/// A binary AAM file built piece by piece, remembering offsets.
struct Binary {
  std::string bytes = "BINARY\nAAM_MESH\n";

  Binary& text(const std::string& s) {
    bytes += s;
    return *this;
  }
  Binary& floats(std::initializer_list<float> values) {
    for (float f : values)
      bytes.append(reinterpret_cast<const char*>(&f), 4);
    return *this;
  }
  Binary& ints(std::initializer_list<int32_t> values) {
    for (int32_t v : values)
      bytes.append(reinterpret_cast<const char*>(&v), 4);
    return *this;
  }
  size_t size() const { return bytes.size(); }

  /// Line and column of an offset: lines counted by LF bytes only.
  Marked at(size_t offset) const {
    Marked m;
    m.text = bytes;
    m.line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < offset; ++i)
      if (bytes[i] == '\n') {
        ++m.line;
        line_start = i + 1;
      }
    m.column = static_cast<uint32_t>(offset - line_start + 1);
    return m;
  }
};

/// A binary triangle: V_List of 3 (values 0, 1, 2 only: no 0x0A byte), an
/// empty or 3-entry TV_List, one triangle with `tex` TI: records.
/// `positions` overrides the 9 coordinates, `tri` the I: record.
struct BinaryTriangle {
  std::vector<float> positions = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
  std::vector<float> tex_coords = {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f};
  std::vector<int32_t> tri = {0, 1, 2, 1};
  std::vector<int32_t> ti = {0, 1, 2};
  std::string vlist_count = "3";

  size_t positions_at = 0, tex_at = 0, tri_at = 0, ti_at = 0, vlist_count_at = 0;

  Binary build() {
    Binary b;
    b.text("MATERIALS\nMatCount: 0\nENDMATERIALS\nGEOMETRY\nNObj: 1\nNFrames: 1\nAnimation_mode: None\n"
           "Frame: 0\n{\n\tObj: 0 Tri\n\tPar: -1\n\t{\n\tMatID: -1\n\tV_List: ");
    vlist_count_at = b.size();
    b.text(vlist_count + "\n");
    positions_at = b.size();
    for (float f : positions)
      b.floats({f});
    b.text("\tTV_List: " + std::to_string(tex_coords.size() / 2) + "\n");
    tex_at = b.size();
    for (float f : tex_coords)
      b.floats({f});
    b.text("\tI_List: 1 1\n\t\tNEWGROUP: 0\n");
    tri_at = b.size();
    b.text("I: ");
    for (int32_t v : tri)
      b.ints({v});
    ti_at = b.size();
    if (!ti.empty()) {
      b.text("\nTI: ");
      for (int32_t v : ti)
        b.ints({v});
    }
    b.text("\t\tENDGROUP\n\t}\n}\nENDGEOMETRY\n");
    return b;
  }
};

void expect_binary_error(const Binary& b, size_t offset, const std::string& expected,
                         const std::string& found) {
  const Marked m = b.at(offset);
  size_t largest = 0;
  ReadResult r = read_tracked(m.text, &largest);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  const Diagnostic& d = r.diagnostics[0];
  EXPECT_EQ(d.severity, Severity::Error);
  EXPECT_EQ(d.offset, offset) << d.format();
  EXPECT_EQ(d.line, m.line) << d.format();
  EXPECT_EQ(d.column, m.column) << d.format();
  EXPECT_NE(d.expected.find(expected), std::string::npos)
      << "expected '" << expected << "' in: " << d.format();
  EXPECT_NE(d.found.find(found), std::string::npos) << "found '" << found << "' in: " << d.format();
  EXPECT_LT(largest, size_t(1) << 20) << "a count was trusted before it was checked";
}

// ---- the inputs themselves are valid ------------------------------------------------

TEST(Inputs, BasesReadWithoutDiagnostics) {
  for (const std::string* text : {&kBox, &kMulti, &kCharacter, &kFull}) {
    ReadResult r = read_memory(*text);
    EXPECT_TRUE(r.ok()) << all_diagnostics(r);
    EXPECT_TRUE(r.diagnostics.empty()) << all_diagnostics(r);
  }
  ReadResult b = read_memory(BinaryTriangle{}.build().bytes);
  ASSERT_TRUE(b.ok()) << all_diagnostics(b);
  EXPECT_TRUE(b.diagnostics.empty()) << all_diagnostics(b);
  EXPECT_EQ(b.document->encoding, Encoding::Binary);
  ASSERT_EQ(b.document->objects.size(), 1u);
  EXPECT_EQ(b.document->objects[0].positions[2].y, 1.0f);
  EXPECT_EQ(b.document->objects[0].groups[0].tex[0][0][2], 2u);
}

TEST(Diagnostics, FormatNamesFileLineAndColumn) {
  ReadOptions o;
  o.file_name = "box.aam";
  ReadResult r = read_memory(edit(kBox, "V_List: 3", "V_List: x"), o);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  const std::string line = r.diagnostics[0].format();
  EXPECT_EQ(line.rfind("box.aam:25:10: error: expected ", 0), 0u) << line;
  EXPECT_NE(line.find("found 'x'"), std::string::npos) << line;
  ASSERT_NE(r.error(), nullptr);
  EXPECT_EQ(r.error(), &r.diagnostics[0]);
}

TEST(Diagnostics, UnreadableFileIsOneErrorAtLineZero) {
  ReadResult r = read_file("/nonexistent/dir/none.aam");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, 0u);
  EXPECT_EQ(r.diagnostics[0].file, "/nonexistent/dir/none.aam");
}

// ---- empty and truncated files --------------------------------------------------

TEST(Empty, EmptyFile) {
  EXPECT_READ_ERROR("@", "an AAM file", "an empty file");
}

TEST(Empty, OnlyWhiteSpace) {
  EXPECT_READ_ERROR("\n\t \r\n  @", "an AAM file", "an empty file");
}

/// Every prefix of `full` reads without crashing: it succeeds only once the
/// whole of ENDGEOMETRY is in, and otherwise ends with exactly one error
/// located inside the prefix.
void check_all_prefixes(const std::string& full) {
  const size_t end_tag = full.rfind("ENDGEOMETRY");
  ASSERT_NE(end_tag, std::string::npos);
  size_t failures = 0;
  for (size_t n = 0; n <= full.size(); ++n) {
    const std::string prefix = full.substr(0, n);
    size_t largest = 0;
    ReadResult r = read_tracked(prefix, &largest);
    const bool should_succeed = n >= end_tag + std::strlen("ENDGEOMETRY");
    bool good = r.ok() == should_succeed && largest < (size_t(1) << 20);
    if (!r.ok()) {
      size_t errors = 0;
      for (const Diagnostic& d : r.diagnostics)
        errors += d.severity == Severity::Error;
      good = good && errors == 1 && r.diagnostics.back().severity == Severity::Error &&
             r.diagnostics.back().offset <= n && r.diagnostics.back().line >= 1 && r.error() != nullptr;
    }
    if (!good && ++failures <= 10)
      ADD_FAILURE() << "prefix of " << n << " bytes: ok " << r.ok() << ", largest allocation " << largest
                    << all_diagnostics(r);
  }
  EXPECT_EQ(failures, 0u);
}

TEST(Truncated, EveryPrefixOfATextFile) {
  check_all_prefixes(kBox);
  check_all_prefixes(kCharacter);
}

TEST(Truncated, EveryPrefixOfACrLfTextFile) {
  std::string crlf;
  for (char c : kMulti)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  check_all_prefixes(crlf);
}

TEST(Truncated, EveryPrefixOfABinaryFile) {
  check_all_prefixes(BinaryTriangle{}.build().bytes);
  // And of a binary file the writer made from the multi-material text.
  check_all_prefixes(write_string(*read_memory(kMulti).document, WriteOptions{Encoding::Binary}));
}

TEST(Truncated, InsideACountLine) {
  EXPECT_READ_ERROR(kBox.substr(0, kBox.find("V_List: ") + 8) + "@", "vertex count", "end of file");
}

TEST(Truncated, InsideABinaryVertexList) {
  BinaryTriangle t;
  Binary b = t.build();
  b.bytes.resize(t.positions_at + 20); // 5 of the 9 floats
  // The count promises 36 bytes; 20 are left: rejected at the count.
  expect_binary_error(b, t.vlist_count_at, "vertex count the file can hold", "3");
}

TEST(Truncated, InsideABinaryTriangleRecord) {
  BinaryTriangle t;
  Binary b = t.build();
  b.bytes.resize(t.tri_at + 3 + 10); // "I: " and 10 of its 16 bytes
  expect_binary_error(b, t.tri_at, "16-byte binary triangle record", "end of file");
}

// ---- counts larger than the file could hold (lying counts) --------------------------

TEST(LyingCount, VListBeyondInt32) {
  EXPECT_READ_ERROR(edit(kBox, "V_List: 3", "V_List: @4000000000"), "vertex count in 0..2147483647",
                    "4000000000");
}

TEST(LyingCount, VList) {
  EXPECT_READ_ERROR(edit(kBox, "V_List: 3", "V_List: @2000000000"), "vertex count the file can hold",
                    "2000000000");
}

TEST(LyingCount, NegativeVList) {
  EXPECT_READ_ERROR(edit(kBox, "V_List: 3", "V_List: @-3"), "vertex count in 0..", "-3");
}

TEST(LyingCount, TVList) {
  EXPECT_READ_ERROR(edit(kBox, "TV_List: 3", "TV_List: @2000000000"),
                    "texture vertex count the file can hold", "2000000000");
}

TEST(LyingCount, IListTriangles) {
  EXPECT_READ_ERROR(edit(kBox, "I_List: 1 1", "I_List: @2000000000 1"), "triangle count the file can hold",
                    "2000000000");
}

TEST(LyingCount, IListGroups) {
  EXPECT_READ_ERROR(edit(kBox, "I_List: 1 1", "I_List: 1 @2000000000"), "group count the file can hold",
                    "2000000000");
}

TEST(LyingCount, MatCount) {
  EXPECT_READ_ERROR(edit(kBox, "MatCount: 1", "MatCount: @2000000000"), "material count the file can hold",
                    "2000000000");
}

TEST(LyingCount, NSubs) {
  EXPECT_READ_ERROR(edit(kMulti, "NSubs: 2", "NSubs: @2000000000"), "sub-material count the file can hold",
                    "2000000000");
}

TEST(LyingCount, NObj) {
  EXPECT_READ_ERROR(edit(kBox, "NObj: 1", "NObj: @2000000000"), "object count the file can hold",
                    "2000000000");
}

TEST(LyingCount, TrackKeys) {
  EXPECT_READ_ERROR(edit(kCharacter, "PsSam: 2", "PsSam: @2000000000"), "key count the file can hold",
                    "2000000000");
}

TEST(LyingCount, CList) {
  EXPECT_READ_ERROR(edit(kBox, "\tTV_List: 3", "\tC_List: @2000000000\n\tTV_List: 3"),
                    "color count the file can hold", "2000000000");
}

TEST(LyingCount, BinaryVListLargerThanTheBytesLeft) {
  for (const char* count : {"1000", "100000000"}) {
    SCOPED_TRACE(count);
    BinaryTriangle t;
    t.vlist_count = count;
    Binary b = t.build();
    // The whole file after the count line is ~120 bytes: 1000 vertices need 12000.
    expect_binary_error(b, t.vlist_count_at, "vertex count the file can hold", count);
  }
}

TEST(LyingCount, BinaryTVListLargerThanTheBytesLeft) {
  BinaryTriangle t;
  Binary b = t.build();
  const size_t at = b.bytes.find("TV_List: 3") + 9;
  b.bytes.replace(at, 1, "50");
  expect_binary_error(b, at, "texture vertex count the file can hold", "50");
}

// ---- counts smaller than the data --------------------------------------------------

TEST(ShortCount, VList) {
  EXPECT_READ_ERROR(edit(edit(kBox, "V_List: 3", "V_List: 2"), "\t\t0.0 1.0 0.0", "\t\t@0.0 1.0 0.0"),
                    "an object field", "'0.0'");
}

TEST(ShortCount, TVList) {
  EXPECT_READ_ERROR(
      edit(edit(kBox, "TV_List: 3", "TV_List: 2"), "\t\t0.0 1.0\n\tI_List", "\t\t@0.0 1.0\n\tI_List"),
      "an object field", "'0.0'");
}

TEST(ShortCount, IListTriangles) {
  EXPECT_READ_ERROR(edit(kBox, "\t\tTI: 0 1 2\n", "\t\tTI: 0 1 2\n\t\t@I: 0 2 1 1\n\t\tTI: 0 2 1\n"),
                    "ENDGROUP (I_List: 1 announces 1 triangles)", "another I:");
}

TEST(ShortCount, IListGroups) {
  EXPECT_READ_ERROR(edit(edit(kMulti, "I_List: 2 2", "I_List: 1 1"), "\t\tNEWGROUP: 1", "\t\t@NEWGROUP: 1"),
                    "no more groups (I_List: announced fewer)", "NEWGROUP:");
}

TEST(ShortCount, MatCount) {
  EXPECT_READ_ERROR(edit(kBox, "ENDMATERIALS", "@Mat# 1\n{\n\tName: Extra\n}\nENDMATERIALS"),
                    "ENDMATERIALS (MatCount: 1)", "another material");
}

TEST(ShortCount, NObj) {
  EXPECT_READ_ERROR(edit(kMulti, "\t}\n}\nENDGEOMETRY",
                         "\t}\n\t@Obj: 1 Extra\n\tPar: -1\n\t{\n\tMatID: -1\n\tV_List: 0\n\tTV_List: 0\n"
                         "\tI_List: 0 0\n\t}\n}\nENDGEOMETRY"),
                    "} closing the frame (NObj: 1)", "another Obj:");
}

TEST(ShortCount, TrackKeys) {
  EXPECT_READ_ERROR(edit(kCharacter, "\t\t10 1.0 0.0 0.0\n", "\t\t10 1.0 0.0 0.0\n\t\t@20 2.0 0.0 0.0\n"),
                    "an object field", "'20'");
}

TEST(ShortCount, NFrames) {
  EXPECT_READ_ERROR(edit(edit(kFull, "NFrames: 2", "NFrames: 1"), "Frame: 1", "@Frame: 1"),
                    "ENDGEOMETRY (NFrames: 1)", "another Frame:");
}

TEST(ShortCount, NSubs) {
  // A sub-material beyond NSubs: the reader takes "Sub 1" for the end of the
  // multi-material (its brace missing: a warning) and then fails on it.
  const Marked m = unmark(edit(edit(kMulti, "NSubs: 2", "NSubs: 1"), "\tSub 1", "\t@Sub 1"));
  ReadResult r = read_memory(m.text);
  EXPECT_FALSE(r.ok());
  const Diagnostic* e = r.error();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e, &r.diagnostics.back());
  EXPECT_EQ(e->line, m.line) << e->format();
  EXPECT_EQ(e->column, m.column) << e->format();
  EXPECT_NE(e->found.find("Sub"), std::string::npos) << e->format();
}

// ---- counts larger than the data (but not beyond the file) ---------------------------

TEST(LongCount, VListEatsTheNextTag) {
  EXPECT_READ_ERROR(edit(edit(kBox, "V_List: 3", "V_List: 4"), "\tTV_List: 3", "\t@TV_List: 3"),
                    "a number for a vertex coordinate", "'TV_List:'");
}

TEST(LongCount, IListTrianglesMoreThanTheGroupsHold) {
  EXPECT_READ_ERROR(edit(kBox, "I_List: 1 1", "I_List: @2 1"), "I_List: 1 (the triangles the groups hold)",
                    "I_List: 2");
}

TEST(LongCount, IListGroupsMoreThanThere) {
  EXPECT_READ_ERROR(
      edit(edit(kBox, "I_List: 1 1", "I_List: 1 2"), "\t}\n}\nENDGEOMETRY", "\t@}\n}\nENDGEOMETRY"),
      "NEWGROUP: (I_List: 1 2 announces 2 groups, 1 read)", "'}'");
}

TEST(LongCount, MatCount) {
  EXPECT_READ_ERROR(edit(edit(kBox, "MatCount: 1", "MatCount: 2"), "ENDMATERIALS", "@ENDMATERIALS"),
                    "Mat# 1 (MatCount: 2 announces 2 materials)", "ENDMATERIALS");
}

TEST(LongCount, NObj) {
  EXPECT_READ_ERROR(edit(edit(kBox, "NObj: 1", "NObj: 2"), "\t}\n}\nENDGEOMETRY", "\t}\n@}\nENDGEOMETRY"),
                    "Obj: (NObj: 2 announces 2 objects, 1 read)", "'}'");
}

TEST(LongCount, TrackKeys) {
  EXPECT_READ_ERROR(
      edit(edit(kCharacter, "PsSam: 2", "PsSam: 3"), "\t}\n}\nENDGEOMETRY", "\t@}\n}\nENDGEOMETRY"),
      "an integer for the key's frame number", "'}'");
}

TEST(LongCount, NFrames) {
  EXPECT_READ_ERROR(edit(edit(kFull, "NFrames: 2", "NFrames: 3"), "ENDGEOMETRY", "@ENDGEOMETRY"),
                    "Frame: (NFrames: 3 announces 3 frames, 2 read)", "ENDGEOMETRY");
}

// ---- indices out of range ---------------------------------------------------------

TEST(Index, VertexIndexBeyondVList) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1", "I: 0 1 @3 1"), "an index into V_List in 0..2", "3");
}

TEST(Index, NegativeVertexIndex) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1", "I: 0 @-1 2 1"), "an index into V_List in 0..2", "-1");
}

TEST(Index, TextureIndexBeyondTVList) {
  EXPECT_READ_ERROR(edit(kBox, "TI: 0 1 2", "TI: 0 1 @3"), "an index into TV_List in 0..2", "3");
}

TEST(Index, TextureIndexIntoAnEmptyTVList) {
  EXPECT_READ_ERROR(edit(edit(kBox, "TV_List: 3\n\t\t0.0 0.0\n\t\t1.0 0.0\n\t\t0.0 1.0\n", "TV_List: 0\n"),
                         "TI: 0 1 2", "TI: @0 1 2"),
                    "no index (TV_List is empty)", "0");
}

TEST(Index, MatIdBeyondTheMaterials) {
  EXPECT_READ_ERROR(edit(kBox, "MatID: 0", "MatID: @1"), "a material id in 0..0 or -1", "1");
}

TEST(Index, MatIdWithoutMaterials) {
  EXPECT_READ_ERROR(edit(kCharacter, "MatID: -1", "MatID: @0"), "MatID: -1 (the file has no materials)", "0");
}

TEST(Index, NegativeGroupIdOnAMultiMaterial) {
  EXPECT_READ_ERROR(edit(kMulti, "NEWGROUP: 1", "NEWGROUP: @-1"), "a sub-material index 0..1 of 'Multi'",
                    "-1");
}

TEST(Index, GroupIdBeyondNSubsIsAWarningWithTheModuloRule) {
  const Marked m = unmark(edit(kMulti, "NEWGROUP: 1", "NEWGROUP: @5"));
  ReadResult r = read_memory(m.text);
  ASSERT_TRUE(r.ok()) << all_diagnostics(r);
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  const Diagnostic& w = r.diagnostics[0];
  EXPECT_EQ(w.severity, Severity::Warning);
  EXPECT_EQ(w.line, m.line);
  EXPECT_EQ(w.column, m.column);
  EXPECT_NE(w.expected.find("a sub-material index 0..1"), std::string::npos) << w.format();
  EXPECT_EQ(w.found, "5");
  EXPECT_NE(w.note.find("5 mod 2 = 1"), std::string::npos) << w.format();
  // The id is kept as written; the material it selects wraps.
  const Document& doc = *r.document;
  EXPECT_EQ(doc.objects[0].groups[1].id, 5);
  const Material* sub = group_material(doc, doc.objects[0], doc.objects[0].groups[1]);
  ASSERT_NE(sub, nullptr);
  EXPECT_EQ(sub->name, "B");
}

TEST(Index, GroupIdBeyondNSubsIsAnErrorInStrictMode) {
  EXPECT_READ_ERROR(edit(kMulti, "NEWGROUP: 1", "NEWGROUP: @5"), "a sub-material index 0..1", "5",
                    strict_options());
}

TEST(Index, BinaryVertexIndexBeyondVList) {
  BinaryTriangle t;
  t.tri = {0, 7, 2, 1};
  Binary b = t.build();
  expect_binary_error(b, t.tri_at + 3 + 4, "an index into V_List in 0..2", "7");
}

TEST(Index, BinaryTextureIndexBeyondTVList) {
  BinaryTriangle t;
  t.ti = {0, 1, 9};
  Binary b = t.build();
  expect_binary_error(b, t.ti_at + 5 + 8, "an index into TV_List in 0..2", "9");
}

// ---- numbers --------------------------------------------------------------------------

TEST(Number, TrailingGarbage) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t1.0 @0.5x 0.0"), "a number for a vertex coordinate",
                    "'0.5x'");
}

TEST(Number, TwoPoints) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t1.0 0.0 @1..2"), "a number for a vertex coordinate",
                    "'1..2'");
}

TEST(Number, GarbageInATextureCoordinate) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0\n", "\t\t@1,0 0.0\n"), "a number for a texture coordinate",
                    "'1,0'");
}

TEST(Number, GarbageInAnIndex) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1", "I: 0 @1x 2 1"), "vertex index", "'1x'");
}

TEST(Number, GarbageInASmoothingMask) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1", "I: 0 1 2 @0.5"), "smoothing-group mask", "'0.5'");
}

TEST(Number, GarbageInAKey) {
  EXPECT_READ_ERROR(edit(kCharacter, "\t\t10 1.0 0.0 0.0", "\t\t10 1.0 @0.0.0 0.0"),
                    "a number for a key value", "'0.0.0'");
}

TEST(Number, NanInAVertex) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t1.0 @nan 0.0"),
                    "a finite number for a vertex coordinate", "'nan'");
}

TEST(Number, InfinityInAVertex) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t@-inf 0.0 0.0"),
                    "a finite number for a vertex coordinate", "'-inf'");
}

TEST(Number, MsvcNanInAVertex) {
  const Marked m = unmark(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t1.0 0.0 @-1.#IND"));
  ReadResult r = read_memory(m.text);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  EXPECT_EQ(r.diagnostics[0].line, m.line);
  EXPECT_EQ(r.diagnostics[0].column, m.column);
  EXPECT_NE(r.diagnostics[0].expected.find("finite"), std::string::npos) << r.diagnostics[0].format();
  EXPECT_EQ(r.diagnostics[0].found, "'-1.#IND'");
  EXPECT_NE(r.diagnostics[0].note.find("MSVC"), std::string::npos) << r.diagnostics[0].format();
}

TEST(Number, MsvcInfinityInAMaterialColor) {
  EXPECT_READ_ERROR(edit(kBox, "\tClass: Standard", "\tClass: Standard\n\tDi: 0.5 @1.#INF 0.5"),
                    "a finite number for Di:", "'1.#INF'");
}

TEST(Number, NanInTheTransform) {
  EXPECT_READ_ERROR(edit(kCharacter, "TM: 1.0 0.0", "TM: 1.0 @NaN"), "a finite number for TM:", "'NaN'");
}

TEST(Number, OutOfFloatRange) {
  EXPECT_READ_ERROR(edit(kBox, "\t\t1.0 0.0 0.0", "\t\t@1e39 0.0 0.0"), "within float range", "'1e39'");
}

TEST(Number, NanBytesInBinaryVertexData) {
  BinaryTriangle t;
  t.positions[4] = std::numeric_limits<float>::quiet_NaN(); // vertex 1, y
  Binary b = t.build();
  expect_binary_error(b, t.positions_at + 4 * 4, "a finite number for a vertex coordinate", "NaN");
}

TEST(Number, InfinityBytesInBinaryTextureData) {
  BinaryTriangle t;
  t.tex_coords[5] = -std::numeric_limits<float>::infinity(); // texture vertex 2, v
  Binary b = t.build();
  expect_binary_error(b, t.tex_at + 5 * 4, "a finite number for a texture coordinate", "infinity");
}

// ---- TI: streams ------------------------------------------------------------------------

TEST(TexStreams, SecondTriangleWithMoreTILines) {
  EXPECT_READ_ERROR(edit(edit(kBox, "I_List: 1 1", "I_List: 2 1"), "\t\tTI: 0 1 2\n",
                         "\t\tTI: 0 1 2\n\t\tI: 0 2 1 1\n\t\tTI: 0 2 1\n\t\t@TI: 0 2 1\n"),
                    "1 TI: line after each I:", "2");
}

TEST(TexStreams, SecondTriangleWithFewerTILines) {
  // The error points right after the last record of the triangle that lacks
  // a TI: line (the end of its I: line).
  EXPECT_READ_ERROR(
      edit(edit(kBox, "I_List: 1 1", "I_List: 2 1"), "\t\tTI: 0 1 2\n", "\t\tTI: 0 1 2\n\t\tI: 0 2 1 1@\n"),
      "1 TI: line after each I:", "0");
}

TEST(TexStreams, ThreeTILines) {
  EXPECT_READ_ERROR(edit(kBox, "\t\tTI: 0 1 2\n", "\t\tTI: 0 1 2\n\t\tTI: 0 1 2\n\t\t@TI: 0 1 2\n"),
                    "at most 2 TI: lines", "a third TI:");
}

TEST(TexStreams, TIBeforeI) {
  EXPECT_READ_ERROR(edit(kBox, "\t\tI: 0 1 2 1\n\t\tTI: 0 1 2\n", "\t\t@TI: 0 1 2\n\t\tI: 0 1 2 1\n"),
                    "I: before TI:", "TI:");
}

TEST(TexStreams, BinaryRecordsWithDifferentTICounts) {
  // Two triangles, the first with a TI: record, the second without.
  BinaryTriangle t;
  Binary b = t.build();
  const size_t end_group = b.bytes.find("\t\tENDGROUP");
  std::string second = "I: ";
  for (int32_t v : {0, 2, 1, 1})
    second.append(reinterpret_cast<const char*>(&v), 4);
  b.bytes.insert(end_group, second);
  const size_t i_list = b.bytes.find("I_List: 1 1");
  b.bytes.replace(i_list, 11, "I_List: 2 1");
  expect_binary_error(b, end_group + second.size(), "1 TI: line after each I:", "0");
}

// ---- animation ---------------------------------------------------------------------------

TEST(Animation, LaterFrameWithADifferentVertexCount) {
  const size_t frame1 = kFull.find("Frame: 1");
  std::string text =
      kFull.substr(0, frame1) + edit(kFull.substr(frame1), "V_List: 3\n", "V_List: @4\n\t\t0.0 0.0 0.0\n");
  EXPECT_READ_ERROR(text, "V_List: 3 (frame 0's vertex count) in frame 1", "4");
}

TEST(Animation, LaterFrameWithAnotherObject) {
  const size_t frame1 = kFull.find("Frame: 1");
  std::string text = kFull.substr(0, frame1) + edit(kFull.substr(frame1), "Obj: 0 Flag", "Obj: @1 Pole");
  EXPECT_READ_ERROR(text, "Obj: 0 Flag (objects keep frame 0's order)", "Obj: 1 Pole");
}

TEST(Animation, LaterFrameWithAnotherParent) {
  const size_t frame1 = kFull.find("Frame: 1");
  std::string text = kFull.substr(0, frame1) + edit(kFull.substr(frame1), "Par: -1", "Par: @0");
  EXPECT_READ_ERROR(text, "Par: -1 (as in frame 0)", "0");
}

TEST(Animation, LaterFrameWithAnotherMaterial) {
  const size_t frame1 = kFull.find("Frame: 1");
  std::string text = kFull.substr(0, frame1) + edit(kFull.substr(frame1), "MatID: 0", "MatID: @-1");
  EXPECT_READ_ERROR(text, "MatID: 0 (as in frame 0)", "-1");
}

TEST(Animation, LaterFrameWithoutPositions) {
  const size_t frame1 = kFull.find("Frame: 1");
  std::string text = kFull.substr(0, frame1) +
                     edit(kFull.substr(frame1),
                          "\tV_List: 3\n\t\t0.0 0.0 1.0\n\t\t1.0 0.0 1.0\n\t\t0.0 1.0 1.0\n\t}", "\t@}");
  EXPECT_READ_ERROR(text, "V_List: of object 'Flag' in frame 1", "'}'");
}

TEST(Animation, UnknownAnimationMode) {
  EXPECT_READ_ERROR(edit(kBox, "Animation_mode: None", "Animation_mode: @Partial"),
                    "None, Full or Keyframe after Animation_mode:", "'Partial'");
}

TEST(Animation, SecondFrameWithoutFullMode) {
  EXPECT_READ_ERROR(
      edit(edit(kFull, "Animation_mode: Full", "Animation_mode: None"), "Frame: 1", "@Frame: 1"),
      "ENDGEOMETRY (Animation_mode: None has a single frame)", "a second Frame:");
}

TEST(Animation, TrackWithoutAnimCtrl) {
  EXPECT_READ_ERROR(edit(kCharacter, "\tAnim_Ctrl: Y\n\tPsSam: 2", "\t@PsSam: 2"), "Anim_Ctrl: Y before",
                    "PsSam:");
}

// ---- structure ----------------------------------------------------------------------------

TEST(Structure, MissingVList) {
  std::string text = edit(kCharacter, "\tV_List: 3\n\t\t0.0 0.0 0.0\n\t\t1.0 0.0 0.0\n\t\t0.0 1.0 0.0\n", "");
  text = edit(text, "I_List: 1 1\n\t\tNEWGROUP: 0\n\t\tI: 0 1 2 0\n\t\tENDGROUP\n", "I_List: 0 0\n");
  EXPECT_READ_ERROR(edit(text, "\t}\n}\nENDGEOMETRY", "\t@}\n}\nENDGEOMETRY"), "V_List: in object 'Bone'",
                    "'}'");
}

TEST(Structure, MaterialsNestedTooDeep) {
  // 65 levels of multi-material below Mat# 0 (the reader takes 64).
  std::string text = "AAM_MESH\nMATERIALS\nMatCount: 1\nMat# 0\n{\nClass: Multi\nNSubs: 1\n";
  for (int level = 1; level < 65; ++level)
    text += "Sub 0\n{\nClass: Multi\nNSubs: 1\n";
  text += "Sub 0@\n{\nClass: Standard\n}\n";
  for (int level = 0; level < 65; ++level)
    text += "}\n";
  text += "ENDMATERIALS\nGEOMETRY\nNObj: 0\nNFrames: 1\nAnimation_mode: None\nFrame: 0\n{\n}\nENDGEOMETRY\n";
  EXPECT_READ_ERROR(text, "nested at most 64 deep", "deeper");
  // One level less reads.
  std::string ok = text;
  const size_t last_multi = ok.rfind("Sub 0\n{\nClass: Multi\nNSubs: 1\n");
  ok.erase(last_multi, std::strlen("Sub 0\n{\nClass: Multi\nNSubs: 1\n"));
  ok.erase(ok.find("}\nENDMATERIALS"), 2);
  ok.erase(ok.find('@'), 1);
  ReadResult r = read_memory(ok);
  EXPECT_TRUE(r.ok()) << all_diagnostics(r);
}

TEST(Structure, NumberWhereATagBelongs) {
  EXPECT_READ_ERROR(edit(kBox, "\tMatID: 0\n", "\tMatID: 0\n\t@12 13\n"), "an object field", "'12'");
}

TEST(Structure, TrailingDataAfterEndgeometry) {
  EXPECT_READ_ERROR(kBox + "@12 0.5\n", "end of file after ENDGEOMETRY", "'12'");
}

TEST(Structure, UnknownLinesAreErrorsInStrictMode) {
  EXPECT_READ_ERROR(edit(kBox, "\tMatID: 0\n", "\tMatID: 0\n\t@Custom: 1\n"), "a known tag", "'Custom:'",
                    strict_options());
}

TEST(Structure, MissingBraceIsAnErrorInStrictMode) {
  EXPECT_READ_ERROR(edit(kBox, "Par: -1\n\t{\n\tMatID:", "Par: -1\n\t@MatID:"), "{ opening the object",
                    "'MatID:'", strict_options());
}

TEST(Structure, UnknownGeometryFlag) {
  EXPECT_READ_ERROR(edit(kBox, "GEOMETRY SmGEnabled", "GEOMETRY @Smooth"),
                    "SmGEnabled or end of line after GEOMETRY", "'Smooth'");
}

TEST(Structure, YesNoFlagOtherThanYOrN) {
  EXPECT_READ_ERROR(edit(kBox, "Tx: Y", "Tx: @Maybe"), "Y or N after Tx:", "'Maybe'");
}

TEST(Structure, MirrorFlagOutOfRange) {
  EXPECT_READ_ERROR(edit(kCharacter, "Mir: 0", "Mir: @2"), "Mir: in 0..1", "2");
}

TEST(Structure, SmoothingMaskBeyond32Bits) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1", "I: 0 1 2 @4294967296"), "smoothing-group mask in",
                    "4294967296");
}

TEST(Structure, TriangleWithThreeNumbers) {
  EXPECT_READ_ERROR(edit(kBox, "I: 0 1 2 1\n\t\tTI:", "I: 0 1 2\n\t\t@TI:"), "smoothing-group mask", "'TI:'");
}

TEST(Structure, RepeatedObjectField) {
  EXPECT_READ_ERROR(edit(kBox, "\tTV_List: 3", "\t@V_List: 0\n\tTV_List: 3"), "each object field once",
                    "a second 'V_List:'");
}

TEST(Structure, RepeatedTextureSlot) {
  EXPECT_READ_ERROR(edit(kBox, "\tTS: N", "\t@Tx: N\n\tTS: N"), "each of Tx: and TS: once", "a second 'Tx:'");
}

/// The read succeeds with one warning at the marker; strict mode makes it
/// the one error, at the same place.
void expect_warning(const std::string& with_marker, const std::string& expected) {
  const Marked m = unmark(with_marker);
  ReadResult r = read_memory(m.text);
  ASSERT_TRUE(r.ok()) << all_diagnostics(r);
  ASSERT_EQ(r.diagnostics.size(), 1u) << all_diagnostics(r);
  EXPECT_EQ(r.diagnostics[0].severity, Severity::Warning);
  EXPECT_EQ(r.diagnostics[0].line, m.line) << r.diagnostics[0].format();
  EXPECT_EQ(r.diagnostics[0].column, m.column) << r.diagnostics[0].format();
  EXPECT_NE(r.diagnostics[0].expected.find(expected), std::string::npos) << r.diagnostics[0].format();
  ReadResult s = read_memory(m.text, strict_options());
  EXPECT_FALSE(s.ok());
  ASSERT_EQ(s.diagnostics.size(), 1u) << all_diagnostics(s);
  EXPECT_EQ(s.diagnostics[0].severity, Severity::Error);
  EXPECT_EQ(s.diagnostics[0].line, m.line);
  EXPECT_EQ(s.diagnostics[0].column, m.column);
}

TEST(Warnings, RepeatedMaterialFieldIsKept) {
  SCOPED_TRACE("repeated Name:");
  expect_warning(edit(kBox, "\tClass: Standard", "\tClass: Standard\n\t@Name: Again"), "each field once");
}

TEST(Warnings, SkinWeightsAreKeptVerbatim) {
  SCOPED_TRACE("SKIN: Y");
  expect_warning(edit(kBox, "\tTV_List: 3", "\tSKIN: Y\n\t@1 0.5\n\t2 0.5\n\tTV_List: 3"), "SKIN: N or");
}

TEST(Warnings, MaterialsNumberedOutOfOrder) {
  SCOPED_TRACE("Mat# 3");
  expect_warning(edit(edit(kBox, "Mat# 0", "Mat# @3"), "MatID: 0", "MatID: 3"), "numbered in order");
}

TEST(Warnings, SubMaterialsNumberedOutOfOrder) {
  SCOPED_TRACE("Sub 7");
  expect_warning(edit(kMulti, "\tSub 1", "\tSub @7"), "numbered in order");
}

TEST(Structure, MissingMatIdIsAWarning) {
  const Marked m =
      unmark(edit(edit(kCharacter, "\tMatID: -1\n", ""), "\t}\n}\nENDGEOMETRY", "\t@}\n}\nENDGEOMETRY"));
  ReadResult r = read_memory(m.text);
  ASSERT_TRUE(r.ok()) << all_diagnostics(r);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, m.line);
  EXPECT_EQ(r.diagnostics[0].column, m.column);
  EXPECT_EQ(r.document->objects[0].material_id, -1);
  ReadResult s = read_memory(m.text, strict_options());
  EXPECT_FALSE(s.ok());
}


TEST(Warnings, EachKindIsStoredAHundredTimesThenCounted) {
  // 1000 stray braces after ENDMATERIALS: 100 are listed with their lines,
  // then one warning at the 101st counts the other 900. Memory and output
  // stay bounded whatever the file holds.
  std::string braces;
  for (int i = 0; i < 1000; ++i)
    braces += "}\n";
  const std::string text = edit(kBox, "ENDMATERIALS\n", "ENDMATERIALS\n" + braces);
  ReadResult r = read_memory(text);
  ASSERT_TRUE(r.ok()) << all_diagnostics(r);
  ASSERT_EQ(r.diagnostics.size(), 101u);
  const uint32_t first = r.diagnostics[0].line; // the line after ENDMATERIALS
  for (size_t i = 0; i < 100; ++i)
    EXPECT_EQ(r.diagnostics[i].line, first + i);
  const Diagnostic& more = r.diagnostics[100];
  EXPECT_EQ(more.severity, Severity::Warning);
  EXPECT_EQ(more.line, first + 100) << "at the first one not listed";
  EXPECT_EQ(more.found, "900 more like the 100 above, from here on");
}

TEST(Warnings, QuotedTokensAreShortAndEscaped) {
  // An unknown tag of 10,000 bytes with a terminal escape sequence: the
  // warning quotes at most 40 bytes, every control byte as \xNN.
  const std::string token = "\x1b[31mRED" + std::string(10000, 'x') + ":";
  ReadResult r = read_memory(edit(kBox, "ENDMATERIALS\n", "ENDMATERIALS\n" + token + " 1\n"));
  ASSERT_TRUE(r.ok()) << all_diagnostics(r);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  const std::string line = r.diagnostics[0].format();
  EXPECT_LT(line.size(), 200u) << line;
  EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
  EXPECT_NE(line.find("'\\x1b[31mREDxxxx"), std::string::npos) << line;
  EXPECT_NE(line.find("...'"), std::string::npos) << line;
}

} // namespace
} // namespace aam
