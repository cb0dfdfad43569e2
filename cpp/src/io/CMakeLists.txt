# Rig IO (wire protocol, serial and SocketCAN transports, calibration) and the real-time
# pieces (safety helpers, SPSC ring, log writer, RigLoop). Needs only the C++ standard
# library and POSIX; TOML config loading lives in apps/ (optional toml++).
softgrip_layer(io
  SOURCES cobs.cpp crc32.cpp messages.cpp frame_codec.cpp can_mapping.cpp serial_transport.cpp
          socketcan_transport.cpp calibration.cpp tip_datagram.cpp board_emulator.cpp realtime.cpp log_writer.cpp
          frame_admission.cpp replay_transport.cpp rig_loop.cpp
  DEPS softgrip_model)  # control: headers only (ControllerT)
find_package(Threads REQUIRED)
target_link_libraries(softgrip_io PUBLIC Threads::Threads)
