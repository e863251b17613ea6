# hil: real SocketCAN inside the QEMU microVM (issue 8).
include(${CMAKE_CURRENT_SOURCE_DIR}/can.cmake OPTIONAL)

# The harness itself (tests/hil/run-in-vm, README.md here). Each VM run is a few seconds of
# TCG boot, so the checks are packed into few runs; the VMs may run in parallel (ctest -j).
set(RG_HIL_PY /usr/bin/python3)  # Debian's: sees python3-can on the host side too
set(RG_RUN_IN_VM ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm)
add_test(NAME hil.vm_vcan
  COMMAND ${RG_HIL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_vm_vcan.py ${RG_RUN_IN_VM})
add_test(NAME hil.vm_exit_codes
  COMMAND ${RG_HIL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_vm_exit_codes.py ${RG_RUN_IN_VM})
# TIMEOUT well above the runs' own --timeout, so the harness reports a hang, not ctest.
set_tests_properties(hil.vm_vcan PROPERTIES LABELS hil TIMEOUT 300)
set_tests_properties(hil.vm_exit_codes PROPERTIES LABELS hil TIMEOUT 600)
# The daemon on real SocketCAN (issues 8/9): ringguardd --can vcan0 inside the VM, fed by
# canplayer, captured by candump, checked with canmatrix on the host (~40 s).
add_test(NAME hil.daemon_can
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon_can.py
          ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm $<TARGET_FILE:ringguardd> $<TARGET_FILE:ringguard>
          $<TARGET_FILE:ringguard_can_tool> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/daemon_can)
# RUN_SERIAL: the emulated CPU shares the host; beside other VMs or builds its frame timing
# degrades past what a test cell would ever do (measured: heartbeat 0.34 s, 45 % of the
# capture lost with three VMs on two cores).
set_tests_properties(hil.daemon_can PROPERTIES LABELS hil TIMEOUT 600 RUN_SERIAL TRUE)
# The simulator's scenarios on real SocketCAN (issue 9): warm-up, starvation, hot spot, sensor
# and bus faults, each into a fresh ringguardd --can vcan0 in one VM (~2 min), checked from
# candump's capture and the daemon's record; prints the input-frame -> guard-frame latency.
add_test(NAME hil.daemon_scenarios
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon_scenarios.py
          ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm $<TARGET_FILE:ringguardd> $<TARGET_FILE:ringguard>
          $<TARGET_FILE:ringguard_can_tool> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/daemon_scenarios)
set_tests_properties(hil.daemon_scenarios PROPERTIES LABELS hil TIMEOUT 900 RUN_SERIAL TRUE)
