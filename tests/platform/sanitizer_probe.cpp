// Proves the host-sanitize build really sanitizes: `ubsan` overflows a signed int, `asan` reads
// past a stack array. Each must stop the program with the sanitizer's report (see CMakeLists).

#include <cstring>

namespace {

__attribute__((noinline)) int overflow(int value) {
  return value + 1;
}

// UBSan's own bounds and object-size checks would catch this first; this probe is ASan's.
__attribute__((noinline, no_sanitize("undefined"))) int read_past(int index) {
  volatile int values[4] = {1, 2, 3, 4};
  volatile int* through_pointer = values;  // past UBSan's bounds check, for ASan to catch
  return through_pointer[index];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "ubsan") == 0) {
    return overflow(0x7FFFFFFF - 2 + argc);  // argc keeps it a run-time value
  }
  if (argc == 2 && std::strcmp(argv[1], "asan") == 0) {
    return read_past(argc + 2);  // index 4 of 4
  }
  return 0;
}
