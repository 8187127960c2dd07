// libFuzzer target for the OBJ and STL readers (libaamio/interop/src).
//
// Every input goes through the OBJ reader, strict and lenient (with the
// input's second half offered as the material library any `mtllib` names,
// so the MTL parser is fuzzed too), and through the STL reader. Each must
// succeed or fail cleanly: no crash, no sanitizer report, no hang, no throw,
// and no allocation out of proportion to the input. A failure is one line
// starting with the file name; a success is a document the writer can take
// (check_document), whose objects' texture vertices are distinct, whose
// triangles repeat no vertex, whose normals (when set) cover every triangle,
// which survives an AAM write and read unchanged (normals aside: AAM has
// none), and which, in strict mode, counts no invalid face. A broken promise
// prints what broke and aborts, which libFuzzer reports as a crash with the
// input saved.
//
// Build (not part of CMake yet):
//   clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -Ilibaamio/include
//     -Ilibaamio/interop/include -Ilibaamio/interop/src fuzz/fuzz_obj_stl.cpp
//     libaamio/interop/src/obj_reader.cpp libaamio/interop/src/stl_reader.cpp
//     libaamio/interop/src/polygon.cpp -Lbuild -laamio -Wl,-rpath,build
#include "obj_reader.h"
#include "stl_reader.h"

#include <aam/aamio.h>

#include "allocation_tracking.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>

namespace {

// The densest OBJ input: a polygon `f 1 2 3 2 3 2 ...` gives a triangle per
// 2 bytes, each held as 40 bytes of corners while parsing, then 16 + 12 +
// 12 bytes in the document (triangle, TI, normal indices), plus the
// polygon's scratch (positions, plane, links: about 40 bytes per corner);
// vector growth doubles that. 256x plus a small allowance separates that
// from a count that sized an allocation the bytes do not back.
constexpr int64_t kPeakPerInputByte = 256;
constexpr int64_t kPeakAllowance = 1 << 20;

[[noreturn]] void broken(const char* reader, const char* promise, const std::string& detail) {
  std::fprintf(stderr, "\nfuzz_obj_stl: %s: broken promise: %s\n%.*s\n", reader, promise,
               static_cast<int>(std::min<size_t>(detail.size(), 4096)), detail.data());
  std::abort();
}

uint64_t uv_bits(const aam::Vec2& uv) {
  uint32_t x, y;
  std::memcpy(&x, &uv.x, 4);
  std::memcpy(&y, &uv.y, 4);
  return (static_cast<uint64_t>(x) << 32) | y;
}

aam::Document without_normals(aam::Document d) {
  for (aam::Object& o : d.objects) {
    o.normals.clear();
    for (aam::Group& g : o.groups)
      g.normal_indices.clear();
  }
  return d;
}

template <class Read>
void check(const char* name, const char* file, bool lenient, std::string_view bytes, Read read) {
  aam::Document doc;
  aam::MeshReadStats stats;
  aam::MeshReadOptions options;
  options.lenient = lenient;
  g_live = g_peak = 0;
  g_tracking = true;
  const aam::Status s = read(bytes, file, options, &doc, &stats);
  g_tracking = false;
  if (g_peak > kPeakAllowance + kPeakPerInputByte * static_cast<int64_t>(bytes.size()))
    broken(name, "allocation in proportion to the input",
           std::to_string(g_peak) + " bytes at peak for " + std::to_string(bytes.size()) + " bytes of input");
  if (!s.ok()) {
    if (s.message.rfind(file, 0) != 0 || s.message.find('\n') != std::string::npos)
      broken(name, "a failure is one line starting with the file name", s.message);
    if (s.code != aam::Status::Code::InvalidInput) broken(name, "bad input is InvalidInput", s.message);
    return;
  }
  if (!lenient && stats.invalid_faces != 0) broken(name, "strict mode drops no face", stats.first_invalid);
  if (lenient && (stats.invalid_faces != 0) == stats.first_invalid.empty())
    broken(name, "the first invalid face is named when there is one", stats.first_invalid);
  for (const std::string& w : stats.warnings)
    if (w.find('\n') != std::string::npos) broken(name, "a warning is one line", w);
  const std::string problem = aam::check_document(doc);
  if (!problem.empty()) broken(name, "documents pass check_document", problem);
  if (doc.triangle_count() == 0) broken(name, "some triangles", "");
  for (const aam::Object& o : doc.objects) {
    std::unordered_set<uint64_t> uvs;
    for (const aam::Vec2& uv : o.tex_coords)
      if (!uvs.insert(uv_bits(uv)).second) broken(name, "texture vertices are distinct", o.name);
    for (const aam::Group& g : o.groups) {
      if (!o.normals.empty() && g.normal_indices.size() != g.triangles.size())
        broken(name, "normals cover every triangle of an object that has them", o.name);
      for (const aam::Triangle& t : g.triangles)
        if (t.v[0] == t.v[1] || t.v[1] == t.v[2] || t.v[0] == t.v[2])
          broken(name, "no triangle repeats a vertex", o.name);
    }
  }
  aam::ReadResult back = aam::read_memory(aam::write_string(doc));
  if (!back.ok()) broken(name, "the document writes and reads back", back.error()->format());
  const std::string diff = aam::first_difference(without_normals(doc), *back.document);
  if (!diff.empty()) broken(name, "the document reads back equal", diff);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  install_allocation_hooks();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string library(bytes.substr(size / 2));
  const aam::interop::MaterialLibraryLoader load = [&](const std::string&, std::string* shown,
                                                       std::string*) -> std::optional<std::string> {
    *shown = "fuzz.mtl";
    return library;
  };
  auto obj = [&](std::string_view b, const std::string& file, const aam::MeshReadOptions& o, aam::Document* d,
                 aam::MeshReadStats* s) { return aam::interop::read_obj(b, file, "fuzz", d, s, o, load); };
  auto stl = [](std::string_view b, const std::string& file, const aam::MeshReadOptions& o, aam::Document* d,
                aam::MeshReadStats* s) { return aam::interop::read_stl(b, file, "fuzz", d, s, o); };
  check("read_obj", "fuzz.obj", false, bytes, obj);
  check("read_obj (lenient)", "fuzz.obj", true, bytes, obj);
  check("read_stl", "fuzz.stl", false, bytes, stl);
  return 0;
}
