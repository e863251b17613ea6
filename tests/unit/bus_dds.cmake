# DDS unit tests (issue 8; bus/README-dds.md). Label unit (ASan runs them); every test name
# starts with Dds or BusContract (`ctest -R "Dds|BusContract"`). Everything runs on lo with the shipped loopback configuration;
# each test picks its own domain id (a table in its file) and a partition unique to its
# process, so ctest's parallel tests and other test runs on the host never cross-talk.

# Deterministic samples, the recording handler, the child-process runner.
add_library(ringguard_dds_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/helpers/dds_support.cpp)
target_include_directories(ringguard_dds_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests/helpers)
target_link_libraries(ringguard_dds_test_support PUBLIC ringguard::bus_dds_core)
ringguard_warnings(ringguard_dds_test_support)

# The other process of the cross-process tests.
add_executable(ringguard_dds_peer ${PROJECT_SOURCE_DIR}/tests/helpers/dds_peer.cpp)
target_link_libraries(ringguard_dds_peer PRIVATE ringguard_dds_test_support ringguard::bus_dds)
ringguard_warnings(ringguard_dds_peer)

# DDS-free: the publish queue and doorbell; the samples' ranges and their mirror of rt/ and
# models/ enumerations (headers only: the bus may not include them, its test may).
ringguard_test(NAME test_dds_queue LABELS unit
  SOURCES test_dds_queue.cpp
  LIBS ringguard::bus_dds_core)
ringguard_test(NAME test_dds_messages LABELS unit
  SOURCES test_dds_messages.cpp
  LIBS ringguard::bus_dds_core)
target_include_directories(test_dds_messages PRIVATE
  ${PROJECT_SOURCE_DIR}/rt/include ${PROJECT_SOURCE_DIR}/models/include)

# The Bus contract on both transports (loopback, Cyclone in one process).
ringguard_test(NAME test_dds_contract LABELS unit
  SOURCES test_dds_contract.cpp
  LIBS ringguard_dds_test_support ringguard::bus_dds)

# Cyclone only: QoS read back, key set, errors, raw C writer, two processes.
ringguard_test(NAME test_dds_cyclone LABELS unit
  SOURCES test_dds_cyclone.cpp
  LIBS ringguard_dds_test_support ringguard::bus_dds ringguard_bus_dds_types)
target_compile_definitions(test_dds_cyclone PRIVATE
  RINGGUARD_DDS_PEER="$<TARGET_FILE:ringguard_dds_peer>")
add_dependencies(test_dds_cyclone ringguard_dds_peer)
