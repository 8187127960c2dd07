// libFuzzer target for the PLY and OFF readers (libaamio/interop/src).
//
// Every input goes through both readers. Each must succeed or fail cleanly:
// no crash, no sanitizer report, no hang, no throw, and no allocation out
// of proportion to the input (the readers check every count against the
// bytes before sizing anything by it). A failure is one line starting with
// the file name; a success is a document the writer can take
// (check_document), whose texture vertices are distinct, and which survives
// an AAM write and read unchanged. A broken promise prints what broke and
// aborts, which libFuzzer reports as a crash with the input saved.
//
// Build (not part of CMake yet):
//   clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -Ilibaamio/include
//     -Ilibaamio/interop/include -Ilibaamio/interop/src fuzz/fuzz_ply_off.cpp
//     libaamio/interop/src/ply_reader.cpp libaamio/interop/src/off_reader.cpp -Lbuild -laamio
//     -Wl,-rpath,build
#include "off_reader.h"
#include "ply_reader.h"

#include <aam/aamio.h>

#include "allocation_tracking.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_set>

namespace {

// The densest input: a binary face of `uchar` length and `uchar` indices
// gives a 16-byte triangle (and a 12-byte texture triangle with UVs) per
// index byte, about 28 bytes; vector growth doubles that, and the UV map
// adds its nodes. 128x plus a small allowance separates that from a count
// that sized an allocation the bytes do not back.
constexpr int64_t kPeakPerInputByte = 128;
constexpr int64_t kPeakAllowance = 1 << 20;

[[noreturn]] void broken(const char* reader, const char* promise, const std::string& detail) {
  std::fprintf(stderr, "\nfuzz_ply_off: %s: broken promise: %s\n%.*s\n", reader, promise,
               static_cast<int>(std::min<size_t>(detail.size(), 4096)), detail.data());
  std::abort();
}

uint64_t uv_bits(const aam::Vec2& uv) {
  uint32_t x, y;
  std::memcpy(&x, &uv.x, 4);
  std::memcpy(&y, &uv.y, 4);
  return (static_cast<uint64_t>(x) << 32) | y;
}

template <class Reader> void check(const char* name, const char* file, Reader read, std::string_view bytes) {
  aam::Document doc;
  aam::interop::MeshReadStats stats;
  g_live = g_peak = 0;
  g_tracking = true;
  const aam::Status s = read(bytes, file, "fuzz", &doc, &stats);
  g_tracking = false;
  if (g_peak > kPeakAllowance + kPeakPerInputByte * static_cast<int64_t>(bytes.size()))
    broken(name, "allocation in proportion to the input",
           std::to_string(g_peak) + " bytes at peak for " + std::to_string(bytes.size()) + " bytes of input");
  if (!s.ok()) {
    if (s.message.rfind(file, 0) != 0 || s.message.find('\n') != std::string::npos)
      broken(name, "a failure is one line starting with the file name", s.message);
    if (s.code != aam::Status::Code::InvalidInput && s.code != aam::Status::Code::Unsupported)
      broken(name, "bad input is InvalidInput or Unsupported", s.message);
    return;
  }
  const std::string problem = aam::check_document(doc);
  if (!problem.empty()) broken(name, "documents pass check_document", problem);
  if (doc.objects.size() != 1 || doc.objects[0].groups.size() != 1 || doc.triangle_count() == 0)
    broken(name, "one object, one group, some triangles", "");
  const aam::Object& o = doc.objects[0];
  std::unordered_set<uint64_t> uvs;
  for (const aam::Vec2& uv : o.tex_coords)
    if (!uvs.insert(uv_bits(uv)).second) broken(name, "texture vertices are distinct", "");
  for (const aam::Triangle& t : o.groups[0].triangles)
    if (t.v[0] == t.v[1] || t.v[1] == t.v[2] || t.v[0] == t.v[2])
      broken(name, "no triangle repeats a vertex", "");
  aam::ReadResult back = aam::read_memory(aam::write_string(doc));
  if (!back.ok()) broken(name, "the document writes and reads back", back.error()->format());
  const std::string diff = aam::first_difference(doc, *back.document);
  if (!diff.empty()) broken(name, "the document reads back equal", diff);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  install_allocation_hooks();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // note: through lambdas, since the readers take a last parameter (the
  // options) with a default, which a function pointer does not carry.
  check(
      "read_ply", "fuzz.ply",
      [](std::string_view b, const std::string& f, const std::string& o, aam::Document* d,
         aam::interop::MeshReadStats* s) { return aam::interop::read_ply(b, f, o, d, s); },
      bytes);
  check(
      "read_off", "fuzz.off",
      [](std::string_view b, const std::string& f, const std::string& o, aam::Document* d,
         aam::interop::MeshReadStats* s) { return aam::interop::read_off(b, f, o, d, s); },
      bytes);
  return 0;
}
