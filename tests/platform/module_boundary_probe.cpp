// Must not compile: this probe links algo's core only and reaches into the planner module.
// Each module has its own include root, so the include does not resolve
// (platform.module_boundary_refuses_an_unlinked_include).
#include "algo/planner/region.hpp"

int main() {
  return 0;
}
