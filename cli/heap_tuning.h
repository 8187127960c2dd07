// Process-wide heap settings for aamopt (and the benchmarks, which measure
// the configuration aamopt runs with).
#pragma once

#include <malloc.h>

namespace aam::cli {

/// Keeps freed memory in the heap instead of handing it back to the kernel.
/// note: filters allocate and free large arrays step after step (weld,
/// normals, split, reorder on a million triangles each need tens of MB);
/// glibc's defaults return every block above 128 KB to the kernel, so the
/// next step faults it back in, zeroed: measured at about a third of the
/// filters' time (bench_filters, 1M triangles). This is process state, so it
/// lives in the program, never in the libraries.
inline void tune_heap() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's maximum: blocks up to 32 MB come from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // ... and stay there when freed
  mallopt(M_TOP_PAD, 64 << 20);        // grow the heap in 64 MB steps
}

} // namespace aam::cli
