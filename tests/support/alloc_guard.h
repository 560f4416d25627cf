#pragma once
// Counts heap allocations made by *any* code in the process (our libraries, Eigen, MuJoCo,
// libstdc++) while a NoAllocScope is alive, by interposing malloc/calloc/realloc. Stronger than
// EIGEN_RUNTIME_NO_MALLOC, which only sees Eigen allocations in code compiled with it.
// Include from exactly one translation unit of a test program. Under AddressSanitizer or
// ThreadSanitizer, which own malloc themselves, counting is off and kAllocationCounting is
// false (tests skip).

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define S4C_COUNT_ALLOCATIONS 0
#else
#define S4C_COUNT_ALLOCATIONS 1
#endif

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace s4c::testing {
inline constexpr bool kAllocationCounting = S4C_COUNT_ALLOCATIONS;
inline thread_local bool g_counting_allocations = false;
inline thread_local long g_allocations = 0;

/// While alive, counts allocations on this thread; allocations() reads the count.
class NoAllocScope {
 public:
  NoAllocScope() {
    g_allocations = 0;
    g_counting_allocations = true;
  }
  ~NoAllocScope() { g_counting_allocations = false; }
  long allocations() const { return g_allocations; }
};
}  // namespace s4c::testing

#if S4C_COUNT_ALLOCATIONS
extern "C" void* malloc(std::size_t n) {
  if (s4c::testing::g_counting_allocations) ++s4c::testing::g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (s4c::testing::g_counting_allocations) ++s4c::testing::g_allocations;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (s4c::testing::g_counting_allocations) ++s4c::testing::g_allocations;
  return __libc_realloc(p, n);
}
#endif
