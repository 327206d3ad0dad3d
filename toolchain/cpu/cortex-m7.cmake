# Cortex-M7 with the double-precision FPU (FPv5-D16), hard-float ABI.
set(WIPER_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16")
set(WIPER_CPU_HAS_FPU TRUE)
