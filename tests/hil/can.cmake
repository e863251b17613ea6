# CAN hil tests (issue 8): our SocketCAN transport on vcan0 inside the QEMU microVM
# (tests/hil/run-in-vm), captured by candump and decoded with our reader and canmatrix. One
# VM run (~20 s). ringguard_can_tool is defined in tests/integration/bus_can.cmake.
add_test(NAME hil.can
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/can_hil.py host
          ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm $<TARGET_FILE:ringguard_can_tool>
          ${PROJECT_SOURCE_DIR}/bus/dbc/ringguard.dbc ${CMAKE_CURRENT_BINARY_DIR}/can_hil)
set_tests_properties(hil.can PROPERTIES LABELS hil TIMEOUT 420)
