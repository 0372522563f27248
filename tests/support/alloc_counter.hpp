#pragma once
// Per-thread counts of heap allocations and frees, from the interposed
// allocator in alloc_counter.cpp (link that file into the test binary; not
// under sanitizers, which interpose malloc themselves).

#include <cstdint>

namespace skillsynth::test {

/// Allocations (malloc, calloc, realloc, aligned allocators, operator new)
/// made by the calling thread since it started.
[[nodiscard]] std::uint64_t threadAllocations() noexcept;
/// Frees of a non-null pointer (free, operator delete) by the calling thread.
[[nodiscard]] std::uint64_t threadFrees() noexcept;

}  // namespace skillsynth::test
