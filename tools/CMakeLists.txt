find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ringguard/version.hpp @ONLY)

# The engineer's CLI: subcommands over models/ and offline/.
add_executable(ringguard
  ringguard/main.cpp
  ringguard/cmd_kinematics.cpp
  ringguard/cmd_contact.cpp
  ringguard/cmd_section.cpp
  ringguard/options.cpp
)
target_include_directories(ringguard PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated
                                             ${CMAKE_CURRENT_SOURCE_DIR}/ringguard)
target_link_libraries(ringguard PRIVATE ringguard::offline ringguard::models CLI11::CLI11
                                        tomlplusplus::tomlplusplus)
ringguard_warnings(ringguard)

# The daemon: rt + bus + models only, never offline (ARCHITECTURE.md).
add_executable(ringguardd
  ringguardd/main.cpp
)
target_include_directories(ringguardd PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ringguardd PRIVATE ringguard::rt ringguard::bus ringguard::models
                                         CLI11::CLI11)
ringguard_warnings(ringguardd)

# The daemon must never link the offline solvers (ARCHITECTURE.md): fail the configure if a
# change makes it do so, directly or through rt/bus.
foreach(lib ringguardd ringguard_rt ringguard_bus)
  get_target_property(deps ${lib} LINK_LIBRARIES)
  if(deps MATCHES "offline")
    message(FATAL_ERROR "${lib} links ringguard::offline; the daemon must not (ARCHITECTURE.md)")
  endif()
endforeach()
