# CLI tests: the built executables run as a user would run them, checked by
# /usr/bin/python3 scripts (Debian's Python, the one that sees python3-numpy etc.).
set(RG_PY /usr/bin/python3)
add_test(NAME cli.kinematics
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_kinematics.py $<TARGET_FILE:ringguard>)
add_test(NAME cli.ringguardd_check_host COMMAND $<TARGET_FILE:ringguardd> --check-host)
add_test(NAME cli.contact
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_contact.py $<TARGET_FILE:ringguard>)
add_test(NAME cli.section
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_section.py $<TARGET_FILE:ringguard>)
set_tests_properties(cli.section cli.contact cli.kinematics cli.ringguardd_check_host PROPERTIES LABELS integration)
add_test(NAME cli.cycle
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_cycle.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR})
add_test(NAME plot.script
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py
          ${PROJECT_SOURCE_DIR}/tools/plot/ringguard_plot.py)
set_tests_properties(cli.cycle plot.script PROPERTIES LABELS integration)
add_test(NAME cli.thermal
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_thermal.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.thermal PROPERTIES LABELS integration)
add_test(NAME cli.validate
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_validate.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.validate PROPERTIES LABELS integration)
add_test(NAME cli.tables
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_tables.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.tables PROPERTIES LABELS integration)
# Change indication (issue 7): the committed session replayed, outputs equal to the goldens.
add_test(NAME cli.change_indication
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_change_indication.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.change_indication PROPERTIES LABELS integration)

# The bus room (issue 8).
include(${CMAKE_CURRENT_SOURCE_DIR}/bus_can.cmake)
# The daemon end to end on the host (issue 9): SIGTERM, kill -9, corrupt state, SIGHUP,
# the systemd notification protocol, the session record.
add_test(NAME cli.daemon
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon.py $<TARGET_FILE:ringguardd>
          $<TARGET_FILE:ringguard> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.daemon PROPERTIES LABELS integration TIMEOUT 300)
# The session report of a daemon record (tools/plot/session_report.py), on synthetic records.
add_test(NAME cli.session_report
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_session_report.py
          ${PROJECT_SOURCE_DIR}/tools/plot/session_report.py)
set_tests_properties(cli.session_report PROPERTIES LABELS integration TIMEOUT 120)
# The test-cell simulator's scenarios through the loop, and its candump output (issue 9).
add_test(NAME cli.sim_scenarios
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_scenarios.py $<TARGET_FILE:ringguard>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sim_scenarios)
set_tests_properties(cli.sim_scenarios PROPERTIES LABELS integration TIMEOUT 600)
# The daemon over DDS on loopback (issues 8/9): a test-cell participant in the test process.
ringguard_test(NAME test_daemon_dds LABELS integration ONE_PROCESS
  SOURCES test_daemon_dds.cpp
  LIBS ringguard_dds_test_support ringguard::bus_dds)
add_dependencies(test_daemon_dds ringguardd ringguard)
set_tests_properties(test_daemon_dds PROPERTIES TIMEOUT 120)
