# ringguard::bus — transports behind small interfaces (DDS, SocketCAN, candump logs) and
# their end-to-end protection. Never depends on models/.
add_library(ringguard_bus STATIC
  src/e2e.cpp
)
add_library(ringguard::bus ALIAS ringguard_bus)
target_include_directories(ringguard_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(ringguard_bus PUBLIC cxx_std_20)
ringguard_warnings(ringguard_bus)
