// Allocation accounting for the libFuzzer targets (one per program, included
// by its one source file): bytes allocated minus bytes freed while
// `g_tracking` is set, and the peak, so a target can hold a reader to "no
// allocation out of proportion to the input". Needs ASan's allocator (its
// hooks and __sanitizer_get_allocated_size); other builds, e.g. for a
// coverage report, count nothing and the peak stays 0.
#pragma once

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AAM_FUZZ_COUNT_ALLOCATIONS 1
#include <sanitizer/allocator_interface.h>
#endif
#endif
#ifndef AAM_FUZZ_COUNT_ALLOCATIONS
#define AAM_FUZZ_COUNT_ALLOCATIONS 0
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace {

// Signed: blocks allocated before tracking may be freed during it.
// note: libFuzzer runs inputs on one thread, and the hooks only count while
// `g_tracking` is set, so plain globals suffice.
bool g_tracking = false;
int64_t g_live = 0;
int64_t g_peak = 0;

#if AAM_FUZZ_COUNT_ALLOCATIONS
void malloc_hook(const volatile void*, size_t size) {
  if (!g_tracking) return;
  g_live += static_cast<int64_t>(size);
  g_peak = std::max(g_peak, g_live);
}

void free_hook(const volatile void* ptr) {
  if (!g_tracking || !ptr) return;
  g_live -= static_cast<int64_t>(__sanitizer_get_allocated_size(const_cast<const void*>(ptr)));
}
#endif

/// Installs the hooks (from LLVMFuzzerInitialize).
inline void install_allocation_hooks() {
#if AAM_FUZZ_COUNT_ALLOCATIONS
  __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook);
#endif
}

} // namespace
