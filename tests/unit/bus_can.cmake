# CAN unit tests (issue 8): the codec against hand-computed frames and an independent CRC,
# the loopback, controller-state rules and the outbox's ENOBUFS policy, candump logs
# (byte-exact round trip, malformed lines), the replayer's pacing. No CAN needed.
ringguard_test(NAME test_can LABELS unit
  SOURCES test_can_codec.cpp test_can_outbox.cpp test_can_candump.cpp test_can_replay.cpp
  LIBS ringguard::bus)
