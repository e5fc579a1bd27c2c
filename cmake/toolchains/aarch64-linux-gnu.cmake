# Cross build for aarch64 Linux vehicle boards with Debian's g++-aarch64-linux-gnu.
# Tests run under qemu-aarch64 (Debian's qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(LFR_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${LFR_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${LFR_CROSS_TRIPLE}-g++)

# Target libraries come from the cross sysroot or from Debian multiarch (…:arm64 packages,
# installed under /usr/lib/aarch64-linux-gnu); host libraries must never be picked up, so
# a dependency without an aarch64 build simply turns its optional part off.
set(CMAKE_FIND_ROOT_PATH /usr/${LFR_CROSS_TRIPLE} /)
set(CMAKE_LIBRARY_ARCHITECTURE ${LFR_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${LFR_CROSS_TRIPLE}/pkgconfig:/usr/${LFR_CROSS_TRIPLE}/lib/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

find_program(LFR_QEMU_AARCH64 qemu-aarch64)
if(LFR_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${LFR_QEMU_AARCH64} -L /usr/${LFR_CROSS_TRIPLE})
endif()
