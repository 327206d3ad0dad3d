# Cortex-M4F: single-precision FPU (FPv4-SP-D16), hard-float ABI. A double is software here.
set(WIPER_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(WIPER_CPU_HAS_FPU TRUE)
