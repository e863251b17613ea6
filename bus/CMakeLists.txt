# ringguard::bus — transports behind small interfaces (DDS, SocketCAN, candump logs) and
# their end-to-end protection. Never depends on models/.
#   ringguard::bus      E2E protection, the CAN codec (DBC), SocketCAN, candump logs, the
#                       in-process CAN loopback (Linux headers only)        — can.cmake
#   ringguard::bus_dds  Cyclone DDS topics (IDL via idlc), QoS, participant, the in-process
#                       DDS-free loopback                                    — dds.cmake
add_library(ringguard_bus STATIC
  src/e2e.cpp
)
add_library(ringguard::bus ALIAS ringguard_bus)
target_include_directories(ringguard_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(ringguard_bus PUBLIC cxx_std_20)
ringguard_warnings(ringguard_bus)

include(${CMAKE_CURRENT_SOURCE_DIR}/can.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/dds.cmake)
