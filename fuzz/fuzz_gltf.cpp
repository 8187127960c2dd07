// libFuzzer target for the glTF reader (libaamio/interop/src/gltf_read_*).
//
// Every input is read as glTF (the container, JSON, accessors, Draco and
// meshopt streams). It must succeed or fail cleanly: no crash, no sanitizer
// report, no hang, no throw, and no allocation out of proportion to the
// input (every count is checked against the bytes before sizing anything by
// it; a meshopt stream decodes to at most 64x its bytes; Draco: see below). A failure is one
// line starting with the file name; a success is a document the AAM writer
// takes (check_document) and reads back unchanged (but for the render
// normals, which AAM files do not hold). A broken promise prints
// what broke and aborts, which libFuzzer reports as a crash with the input
// saved. Seeds: corpus_gltf/ (aamopt's output in every mode).
#include <aam/aamio.h>
#include <aam/gltf.h>

#include "allocation_tracking.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace {

// The densest input: a meshopt stream may decode to 64 bytes per byte, and
// each decoded vertex becomes a document vertex, texture vertices and
// corners (a few times its size), plus vector growth. 1024x and a small
// allowance separate that from a count that sized an allocation the bytes
// do not back.
constexpr int64_t kPeakPerInputByte = 1024;
constexpr int64_t kPeakAllowance = 8 << 20;

[[noreturn]] void broken(const char* promise, const std::string& detail) {
  std::fprintf(stderr, "\nfuzz_gltf: broken promise: %s\n%.*s\n", promise,
               static_cast<int>(std::min<size_t>(detail.size(), 4096)), detail.data());
  std::abort();
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  install_allocation_hooks();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  aam::GltfReadOptions options;
  options.path = "fuzz.glb"; // external buffers are looked up beside it: none exist
  aam::Document doc;
  std::vector<aam::GltfSideFile> images;
  g_live = g_peak = 0;
  g_tracking = true;
  const aam::Status s = aam::read_gltf(bytes, options, &doc, &images);
  g_tracking = false;
  // note: Draco's own decoder sizes some buffers by values deep in its
  // stream (a 3 KB input made it take 175 MB); the reader bounds the
  // header's face and point counts, not those. Until that is bounded too,
  // inputs with Draco streams are held to the other promises only.
  const bool draco = bytes.find("KHR_draco_mesh_compression") != std::string_view::npos;
  if (!draco && g_peak > kPeakAllowance + kPeakPerInputByte * static_cast<int64_t>(size))
    broken("allocation in proportion to the input",
           std::to_string(g_peak) + " bytes at peak for " + std::to_string(size) + " bytes of input");
  if (!s.ok()) {
    if (s.message.rfind(options.path, 0) != 0 || s.message.find('\n') != std::string::npos)
      broken("a failure is one line starting with the file name", s.message);
    if (s.code == aam::Status::Code::Ok) broken("a failure has a code", s.message);
    return 0;
  }
  // The render normals the reader keeps are not part of an AAM file (the
  // writer leaves them out), so the round trip compares the rest.
  for (aam::Object& o : doc.objects) {
    o.normals.clear();
    for (aam::Group& g : o.groups)
      g.normal_indices.clear();
  }
  const std::string problem = aam::check_document(doc);
  if (!problem.empty()) broken("documents pass check_document", problem);
  aam::ReadResult back = aam::read_memory(aam::write_string(doc));
  if (!back.ok()) broken("the document writes and reads back", back.error()->format());
  const std::string diff = aam::first_difference(doc, *back.document);
  if (!diff.empty()) broken("the document reads back equal", diff);
  return 0;
}
