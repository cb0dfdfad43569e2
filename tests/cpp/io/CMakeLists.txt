softgrip_gtest(test_io
  SOURCES test_protocol.cpp test_tip_datagram.cpp test_tip_receiver.cpp test_can_mapping.cpp test_calibration.cpp test_transports.cpp
  DEPS softgrip_io)
softgrip_gtest(test_decoder_fuzz SOURCES test_decoder_fuzz.cpp test_tip_datagram_fuzz.cpp DEPS softgrip_io)
target_link_libraries(test_io PRIVATE util)
