#pragma once

#include <cstdio>
#include <cstdlib>

// A property a fuzz input broke: said on stderr, then abort() so libFuzzer keeps the input as a
// crash (the sanitizers' findings end a run the same way).
#define FUZZ_CHECK(condition)                                                               \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::fprintf(stderr, "%s:%d: property broken: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)
