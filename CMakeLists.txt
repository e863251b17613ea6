# ringguard — top-level build. Rooms (see ../shared/design/ARCHITECTURE.md):
#   models/  physics kernels, Eigen only (also builds on its own: cmake -S models)
#   offline/ full solves and writers (models, HDF5, TBB, toml++)
#   rt/      the real-time loop (models, bus interfaces, HDF5 at load only)
#   bus/     transports (Cyclone DDS, SocketCAN); never models
#   tools/   the `ringguard` CLI and the `ringguardd` daemon
#   tests/   unit, integration, hil, bench
cmake_minimum_required(VERSION 3.25)
project(ringguard VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RINGGUARD_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(RINGGUARD_BUILD_TESTS "Build the test suite and benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmake)
include(RingguardWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(models)
add_subdirectory(bus)
add_subdirectory(rt)
add_subdirectory(offline)
add_subdirectory(tools)

if(RINGGUARD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
