// Executes an undefined instruction. With UsageFault disabled this escalates to HardFault, so
// the handler must report HFSR.FORCED and CFSR.UNDEFINSTR and exit with the hard-fault code.

#include "board/board.hpp"

int main() {
  wiper::board::init();
  wiper::board::console().write("executing an undefined instruction\n");
  asm volatile("udf #0");
  return 0;  // not reached
}
