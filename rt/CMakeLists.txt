# ringguard::rt — the fixed-step real-time loop and what it needs at start-up.
# May depend on models, bus interfaces and (at load only) HDF5.
find_package(HDF5 REQUIRED COMPONENTS C)  # the artefact loader, at start-up only
find_package(Threads REQUIRED)            # the RT thread settings (pthread_setschedparam …)

add_library(ringguard_rt STATIC
  src/host_capabilities.cpp
  src/artefact.cpp
  src/clock.cpp
  src/inputs.cpp
  src/crank_tracker.cpp
  src/loop_stats.cpp
  src/guard.cpp
  src/loop.cpp
  src/session_log.cpp
  src/wear_state.cpp
  src/record_csv.cpp
  src/can_map.cpp
  src/dds_map.cpp
)
add_library(ringguard::rt ALIAS ringguard_rt)
target_include_directories(ringguard_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ringguard_rt PUBLIC ringguard::models ringguard::bus ringguard::bus_dds_core
                                          Threads::Threads)
target_include_directories(ringguard_rt PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(ringguard_rt PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(ringguard_rt PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_features(ringguard_rt PUBLIC cxx_std_20)
ringguard_warnings(ringguard_rt)
