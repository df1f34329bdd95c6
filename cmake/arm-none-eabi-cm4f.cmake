# Cross toolchain for the knee/ankle BLDC controller board: STM32F405 (Cortex-M4F, single-
# precision FPU). Compiler and CPU flags only: the linker script, build type and
# warnings belong to firmware/CMakeLists.txt.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)

# Bare metal: there is no program to run at configure time, so CMake's compiler checks build a
# static library instead of an executable.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(EXOLEG_CM4F_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${EXOLEG_CM4F_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${EXOLEG_CM4F_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${EXOLEG_CM4F_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${EXOLEG_CM4F_FLAGS}")

# Programs (size, objdump) come from the host; headers-only packages such as Eigen too.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
