// Host benchmarks only: counts every heap allocation made by the code linked statically into
// the benchmark (malloc, calloc, realloc through --wrap; operator new by replacement).

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
long g_allocations = 0;
}

namespace wiper::bench {
long allocations() {
  return g_allocations;
}
}  // namespace wiper::bench

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* pointer, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  ++g_allocations;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* pointer, std::size_t size) {
  ++g_allocations;
  return __real_realloc(pointer, size);
}
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* pointer) noexcept {
  std::free(pointer);
}
void operator delete(void* pointer, std::size_t) noexcept {
  std::free(pointer);
}
