# Tests: GoogleTest through CTest. Labels: unit (fast, no services), integration (CLI and
# cross-room), hil (inside the CAN microVM), slow. Benchmarks live in bench/ and never run
# as tests.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ringguard_test_helpers STATIC
  helpers/tolerance.cpp
  helpers/rng.cpp
)
target_include_directories(ringguard_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/helpers)
target_link_libraries(ringguard_test_helpers PUBLIC GTest::gtest GTest::gmock)
ringguard_warnings(ringguard_test_helpers)

# The allocation counters must be linked into every test executable as objects.
add_library(ringguard_no_alloc OBJECT helpers/no_alloc.cpp)
target_include_directories(ringguard_no_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/helpers)
target_link_libraries(ringguard_no_alloc PUBLIC GTest::gtest)
ringguard_warnings(ringguard_no_alloc)

# ringguard_test(NAME <target> [ONE_PROCESS] LABELS <labels...> SOURCES <files...> LIBS <libs...>)
# Each TEST is its own ctest test (gtest_discover_tests), except with ONE_PROCESS: then the
# whole binary is one ctest test, so a fixture built once per process (e.g. ring tables that
# take minutes under ASan) is built once, not once per TEST.
function(ringguard_test)
  cmake_parse_arguments(T "ONE_PROCESS" "NAME" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ringguard_no_alloc ringguard_test_helpers
                                          GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE
    RINGGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RINGGUARD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ringguard_warnings(${T_NAME})
  if(T_ONE_PROCESS)
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(hil)
add_subdirectory(bench)
