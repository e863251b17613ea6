ringguard_test(NAME test_helpers LABELS unit
  SOURCES test_no_alloc.cpp test_tolerance.cpp test_rng.cpp)
ringguard_test(NAME test_boundaries LABELS unit
  SOURCES test_include_boundary.cpp test_build_flags.cpp)
ringguard_test(NAME test_models LABELS unit
  SOURCES test_kinematics.cpp
  LIBS ringguard::models)
ringguard_test(NAME test_bus LABELS unit
  SOURCES test_e2e.cpp
  LIBS ringguard::bus)
ringguard_test(NAME test_rt LABELS unit
  SOURCES test_host_capabilities.cpp
  LIBS ringguard::rt)
# The real-time loop's building blocks (issue 7): guard (with the config's nested-level rules
# and the no-allocation test of the step pieces together), input mailbox and checks, crank
# tracker, SPSC queue, loop statistics and clocks.
ringguard_test(NAME test_guard LABELS unit
  SOURCES test_guard.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_ring_estimator_speedpath ONE_PROCESS LABELS unit
  SOURCES test_ring_estimator_speedpath.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_cycle_envelope LABELS unit
  SOURCES test_cycle_envelope.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_inputs LABELS unit
  SOURCES test_inputs.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_crank_tracker LABELS unit
  SOURCES test_crank_tracker.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_spsc_queue LABELS unit
  SOURCES test_spsc_queue.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_loop_stats LABELS unit
  SOURCES test_loop_stats.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_greenwood_tripp LABELS unit
  SOURCES test_greenwood_tripp.cpp
  LIBS ringguard::models)
ringguard_test(NAME test_lubricant LABELS unit
  SOURCES test_lubricant.cpp test_wear.cpp
  LIBS ringguard::models)
ringguard_test(NAME test_ring_section LABELS unit
  SOURCES test_ring_section.cpp test_ring_face.cpp
  LIBS ringguard::models)
ringguard_test(NAME test_bore_film LABELS unit
  SOURCES test_bore_film.cpp
  LIBS ringguard::models)
ringguard_test(NAME test_ring_fe LABELS unit
  SOURCES test_ring_fe.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_engine_config LABELS unit
  SOURCES test_engine_config.cpp
  LIBS ringguard::config)
# Whole cycles (~20 s optimised): label slow, so the ASan pass (unit only) skips them.
ringguard_test(NAME test_cycle LABELS slow
  SOURCES test_cycle.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_thermal_fe LABELS unit
  SOURCES test_thermal_fe.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_thermal_loads LABELS unit
  SOURCES test_thermal_loads.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_thermal_stress LABELS unit
  SOURCES test_thermal_stress.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_thermal_rom LABELS unit
  SOURCES test_thermal_rom.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_sapphire_model LABELS unit
  SOURCES test_sapphire_model.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_sapphire_risk LABELS unit
  SOURCES test_sapphire_risk.cpp
  LIBS ringguard::models)
# The artefact container (issue 6): schema, writer and loader; the test damages files with
# the HDF5 C API.
find_package(HDF5 REQUIRED COMPONENTS C)
# One process per binary: the fixture (sapphire model, ring tables on a small grid) is built
# once, not per test.
ringguard_test(NAME test_artefact LABELS unit ONE_PROCESS
  SOURCES test_artefact.cpp
  LIBS ringguard::rt ringguard::offline ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(test_artefact PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_artefact PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
# Sharded ring tables and `tables merge` against the unsharded generator and writer.
# The real-time loop and replay on a small real artefact (issue 7).
ringguard_test(NAME test_loop LABELS unit ONE_PROCESS
  SOURCES test_loop.cpp
  LIBS ringguard::rt ringguard::offline)
# The daemon's wear state, its snapshot hand-over and the record writers (issue 9).
ringguard_test(NAME test_wear_state LABELS unit
  SOURCES test_wear_state.cpp
  LIBS ringguard::rt)
# rt's records onto the CAN messages and the CAN inputs into the mailbox (issue 8).
ringguard_test(NAME test_can_map LABELS unit
  SOURCES test_can_map.cpp
  LIBS ringguard::rt)
# rt's records onto the DDS topics and the DDS inputs into the mailbox (issue 8).
ringguard_test(NAME test_dds_map LABELS unit
  SOURCES test_dds_map.cpp
  LIBS ringguard::rt)
ringguard_test(NAME test_artefact_shards LABELS unit ONE_PROCESS
  SOURCES test_artefact_shards.cpp
  LIBS ringguard::rt ringguard::offline)
# Ring tables + reduced estimator (issue 6): tables vs direct section solves, closed-form
# squeeze, no-allocation; and the estimator's accuracy against the full cycle solve (slow).
# One process: the tables are generated once for all its tests (minutes under ASan).
ringguard_test(NAME test_ring_tables ONE_PROCESS LABELS unit
  SOURCES test_ring_tables.cpp
  LIBS ringguard::offline)
ringguard_test(NAME test_ring_estimator LABELS slow
  SOURCES test_ring_estimator.cpp
  LIBS ringguard::offline)
# The ring estimator with the sapphire thermal sub-step composed in (issue 6, "Speed").
ringguard_test(NAME test_cylinder_estimator LABELS unit
  SOURCES test_cylinder_estimator.cpp
  LIBS ringguard::offline)

# The bus room (issue 8): CAN and DDS, each in its own list.
include(${CMAKE_CURRENT_SOURCE_DIR}/bus_can.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bus_dds.cmake)
