# CMake toolchain file for a Cortex-M4F (ARMv7E-M with the single-precision
# FPU) using Debian's gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib.
#
#   cmake -S <project> -B build-m4 \
#     -DCMAKE_TOOLCHAIN_FILE=<fingersmc>/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake
#
# The core is header-only (Eigen only): the flags below make it build
# without exceptions, RTTI, heap or SIMD (docs/embedded.md). Board files
# (linker script, start-up code) are separate: cmake/boards/<board>/.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(FINGERSMC_ARM_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the cross tools")
find_program(CMAKE_C_COMPILER ${FINGERSMC_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER ${FINGERSMC_ARM_PREFIX}g++ REQUIRED)
find_program(CMAKE_ASM_COMPILER ${FINGERSMC_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_OBJCOPY ${FINGERSMC_ARM_PREFIX}objcopy)
find_program(CMAKE_SIZE ${FINGERSMC_ARM_PREFIX}size)
find_program(CMAKE_NM ${FINGERSMC_ARM_PREFIX}nm)

# No operating system to run a test executable on: try_compile builds a
# static library instead of linking (a link needs a board's linker script).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-M4 with FPv4-SP-D16, floats passed in FPU registers. These define
# the ABI, so they are added to every compile and link line (a user's
# -DCMAKE_C_FLAGS=... replaces the *_FLAGS_INIT below, never these).
set(FINGERSMC_ARM_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
add_compile_options(${FINGERSMC_ARM_CPU_FLAGS})
add_link_options(${FINGERSMC_ARM_CPU_FLAGS})
# Every function and object in its own section, so that --gc-sections drops
# what the firmware never calls.
set(CMAKE_C_FLAGS_INIT "-ffunction-sections -fdata-sections")
# No exceptions, no RTTI, no thread-safe static guards (no RTOS lock to take),
# no atexit registration (firmware never returns from main).
set(CMAKE_CXX_FLAGS_INIT
    "-ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")
# Eigen without heap (any allocation asserts) and without vectorization
# (the M4 has no SIMD unit Eigen could use); no iostream support.
add_compile_definitions(EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_NO_IO)

# Libraries and headers of the target come from the newlib sysroot only;
# packages (Eigen's header-only CMake config in /usr/share/eigen3) may come
# from the host, since they carry no compiled code.
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
