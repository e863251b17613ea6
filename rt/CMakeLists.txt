# ringguard::rt — the fixed-step real-time loop and what it needs at start-up.
# May depend on models, bus interfaces and (at load only) HDF5.
add_library(ringguard_rt STATIC
  src/host_capabilities.cpp
)
add_library(ringguard::rt ALIAS ringguard_rt)
target_include_directories(ringguard_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ringguard_rt PUBLIC ringguard::models ringguard::bus)
target_compile_features(ringguard_rt PUBLIC cxx_std_20)
ringguard_warnings(ringguard_rt)
