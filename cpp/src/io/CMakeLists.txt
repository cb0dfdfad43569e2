# Rig IO: the wire protocol (COBS + CRC-32, CAN mapping), the tip datagram codec, serial and
# SocketCAN transports, calibration, typed link errors, the board emulator. Needs only the C++
# standard library and POSIX; TOML config loading lives in apps/.
# Below rt: nothing here includes rt/ (docs/architecture.md). The wire codec itself is the
# board firmware's C codec (firmware/core, target softgrip_board_codec), wrapped here.
softgrip_layer(io
  SOURCES cobs.cpp crc32.cpp messages.cpp frame_codec.cpp can_table.cpp can_mapping.cpp serial_transport.cpp
          socketcan_transport.cpp calibration.cpp tip_datagram.cpp tip_receiver.cpp board_emulator.cpp)
target_link_libraries(softgrip_io PUBLIC softgrip_board_codec)
