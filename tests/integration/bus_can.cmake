# CAN integration tests (issue 8): the codec against the DBC through canmatrix (both
# directions) and our candump logs through python-can, checked by /usr/bin/python3 scripts.
# ringguard_can_tool (tests/hil/can_tool.cpp) is the C++ side; the hil tests use it too.
add_executable(ringguard_can_tool ${PROJECT_SOURCE_DIR}/tests/hil/can_tool.cpp)
target_link_libraries(ringguard_can_tool PRIVATE ringguard::bus)
ringguard_warnings(ringguard_can_tool)

add_test(NAME can.dbc_crosscheck
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_can_dbc_crosscheck.py
          $<TARGET_FILE:ringguard_can_tool> ${PROJECT_SOURCE_DIR}/bus/dbc/ringguard.dbc
          ${CMAKE_CURRENT_BINARY_DIR}/can_dbc_crosscheck)
add_test(NAME can.python_can_logreader
  COMMAND ${RG_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_can_python_can.py
          $<TARGET_FILE:ringguard_can_tool> ${PROJECT_SOURCE_DIR}/tests/data/can/sample.log
          ${CMAKE_CURRENT_BINARY_DIR}/can_python_can)
set_tests_properties(can.dbc_crosscheck can.python_can_logreader PROPERTIES LABELS integration)
