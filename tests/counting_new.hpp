// SPDX-License-Identifier: BSD-3-Clause
// Counting replacements of every form of the global operator new and
// delete, for the no-heap tests. Include it in exactly one translation unit
// of a test executable (the replacements are definitions). While
// heapcheck::armed is set, each operator new call adds one to
// heapcheck::news; every form is replaced, so that matched pairs stay
// matched (ASan checks new/delete pairing).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace heapcheck {
/// operator new calls while armed.
inline std::atomic<int> news{0};
inline std::atomic<bool> armed{false};
}  // namespace heapcheck

// GCC sees free() on memory from ::operator new once the replacements are
// inlined, and warns, although they use malloc/free as a matched pair.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// ---- counting replacements of the global allocation functions ------------
namespace {
void* countedAlloc(std::size_t n) {
  if (heapcheck::armed.load()) heapcheck::news.fetch_add(1);
  return std::malloc(n == 0 ? 1 : n);
}
void* countedAlignedAlloc(std::size_t n, std::align_val_t a) {
  if (heapcheck::armed.load()) heapcheck::news.fetch_add(1);
  const std::size_t al = static_cast<std::size_t>(a);
  const std::size_t size = ((n == 0 ? 1 : n) + al - 1) / al * al;  // aligned_alloc wants a multiple
  return std::aligned_alloc(al, size);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = countedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = countedAlloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return countedAlloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return countedAlloc(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = countedAlignedAlloc(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = countedAlignedAlloc(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlignedAlloc(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlignedAlloc(n, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
