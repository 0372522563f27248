// The interposed allocator of the zero-allocation tests: malloc/free/calloc/
// realloc, the aligned allocators and every operator new/delete, counted per
// thread (alloc_counter.hpp). Linked into a test binary, it replaces glibc's
// entry points for the whole binary; glibc's own functions do the work.

#include "alloc_counter.hpp"

#include <malloc.h>

#include <cerrno>
#include <cstdlib>
#include <new>

// ---- The interposed allocator: glibc's own entry points underneath.
// NOLINTBEGIN(bugprone-reserved-identifier,readability-identifier-naming): glibc's names
extern "C" {
void* __libc_malloc(std::size_t size);
void __libc_free(void* ptr);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}
// NOLINTEND(bugprone-reserved-identifier,readability-identifier-naming)

namespace {
// constinit primitives in the executable's static TLS: reading them from
// inside malloc never calls back into the allocator.
constinit thread_local std::uint64_t t_allocs = 0;
constinit thread_local std::uint64_t t_frees = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  ++t_allocs;
  return __libc_malloc(size);
}
void free(void* ptr) {
  if (ptr != nullptr) {
    ++t_frees;
  }
  __libc_free(ptr);
}
void* calloc(std::size_t count, std::size_t size) {
  ++t_allocs;
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  ++t_allocs;
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++t_allocs;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++t_allocs;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++t_allocs;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}
}

namespace {
void* countedNew(std::size_t size) {
  ++t_allocs;
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* countedAlignedNew(std::size_t size, std::align_val_t alignment) {
  ++t_allocs;
  void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void countedDelete(void* p) noexcept {
  if (p != nullptr) {
    ++t_frees;
  }
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t size) {
  return countedNew(size);
}
void* operator new[](std::size_t size) {
  return countedNew(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++t_allocs;
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  ++t_allocs;
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAlignedNew(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAlignedNew(size, a);
}
void operator delete(void* p) noexcept {
  countedDelete(p);
}
void operator delete[](void* p) noexcept {
  countedDelete(p);
}
void operator delete(void* p, std::size_t) noexcept {
  countedDelete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  countedDelete(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  countedDelete(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  countedDelete(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  countedDelete(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  countedDelete(p);
}

namespace skillsynth::test {

std::uint64_t threadAllocations() noexcept {
  return t_allocs;
}

std::uint64_t threadFrees() noexcept {
  return t_frees;
}

}  // namespace skillsynth::test
