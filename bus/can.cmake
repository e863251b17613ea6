# CAN side of ringguard::bus (issue 8): sources added to ringguard_bus. Linux headers only.
#   can_codec        the bus/dbc/ringguard.dbc messages: encode / decode / E2E counter check
#   can_controller_state  error frames → error active / warning / passive / bus-off
#   can_transport    the transport interface; can_loopback (in process), socketcan (raw socket)
#   can_outbox       the guard's send scheduler (ENOBUFS policy, alive counters)
#   candump_log      candump -L reader / writer; can_replay  paced replay onto a transport
target_sources(ringguard_bus PRIVATE
  src/can_codec.cpp
  src/can_controller_state.cpp
  src/can_transport.cpp
  src/can_loopback.cpp
  src/can_outbox.cpp
  src/candump_log.cpp
  src/can_replay.cpp
  src/socketcan.cpp
)
