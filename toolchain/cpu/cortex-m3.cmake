# Cortex-M3: no FPU. Floating point is emulated in software; this is the fixed-point build.
set(WIPER_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(WIPER_CPU_HAS_FPU FALSE)
