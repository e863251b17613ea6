find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# The engine configuration in TOML (tools/config/README.md): shared by the CLI and, later,
# the daemon; toml++ stays out of models/.
add_library(ringguard_config STATIC config/engine_config_toml.cpp)
add_library(ringguard::config ALIAS ringguard_config)
target_include_directories(ringguard_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ringguard_config PUBLIC ringguard::models PRIVATE tomlplusplus::tomlplusplus)
ringguard_warnings(ringguard_config)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ringguard/version.hpp @ONLY)

# The test-cell session simulator (`ringguard sim`, tests): offline physics, rt's session-log
# writer and bus/'s CAN codec; never linked into the daemon.
add_library(ringguard_sim STATIC sim/test_cell_sim.cpp)
add_library(ringguard::sim ALIAS ringguard_sim)
target_include_directories(ringguard_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(ringguard_sim PUBLIC ringguard::offline ringguard::rt ringguard::bus
                                           ringguard::models)
ringguard_warnings(ringguard_sim)

# The engineer's CLI: subcommands over models/ and offline/.
add_executable(ringguard
  ringguard/main.cpp
  ringguard/cmd_kinematics.cpp
  ringguard/cmd_contact.cpp
  ringguard/cmd_section.cpp
  ringguard/cmd_cycle.cpp
  ringguard/cmd_thermal.cpp
  ringguard/cmd_plot.cpp
  ringguard/cmd_tables.cpp
  ringguard/cmd_inspect.cpp
  ringguard/cmd_validate.cpp
  ringguard/cmd_replay.cpp
  ringguard/cmd_monitor.cpp
  ringguard/cmd_sim.cpp
  ringguard/options.cpp
)
target_include_directories(ringguard PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated
                                             ${CMAKE_CURRENT_SOURCE_DIR}/ringguard)
target_link_libraries(ringguard PRIVATE ringguard::sim ringguard::offline ringguard::rt ringguard::config ringguard::models ringguard::bus_dds CLI11::CLI11
                                        tomlplusplus::tomlplusplus)
target_compile_definitions(ringguard PRIVATE
  RINGGUARD_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/ringguard_plot.py"
  RINGGUARD_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/configs/optical_engine.toml")
ringguard_warnings(ringguard)

# The daemon: rt + bus + models (+ the TOML reader) only, never offline (ARCHITECTURE.md).
# Its default engine is the optical engine's configuration, embedded at build time.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/configs/optical_engine.toml RINGGUARD_EMBEDDED_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/configs/optical_engine.toml)
configure_file(ringguardd/embedded_config.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_config.hpp @ONLY)
add_executable(ringguardd
  ringguardd/main.cpp
  ringguardd/daemon.cpp
  ringguardd/sd_notify.cpp
  ringguardd/session_record.cpp
  ringguardd/can_adapter.cpp
  ringguardd/dds_adapter.cpp
)
target_include_directories(ringguardd PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated
                                              ${CMAKE_CURRENT_SOURCE_DIR}/ringguardd)
target_link_libraries(ringguardd PRIVATE ringguard::rt ringguard::bus ringguard::bus_dds
                                         ringguard::models ringguard::config CLI11::CLI11)
ringguard_warnings(ringguardd)

# The daemon must never link the offline solvers (ARCHITECTURE.md): fail the configure if a
# change makes it do so, directly or through rt/bus.
foreach(lib ringguardd ringguard_rt ringguard_bus)
  get_target_property(deps ${lib} LINK_LIBRARIES)
  if(deps MATCHES "offline")
    message(FATAL_ERROR "${lib} links ringguard::offline; the daemon must not (ARCHITECTURE.md)")
  endif()
endforeach()
