softgrip_gtest(test_io
  SOURCES test_protocol.cpp test_tip_datagram.cpp test_can_mapping.cpp test_safety.cpp test_calibration.cpp test_transports.cpp
  DEPS softgrip_io)
# Own executable: it interposes malloc to count allocations (heap_allocations.hpp).
softgrip_gtest(test_rig_loop SERIAL SOURCES test_rig_loop.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_io)
softgrip_gtest(test_decoder_fuzz SOURCES test_decoder_fuzz.cpp test_tip_datagram_fuzz.cpp DEPS softgrip_io)
target_link_libraries(test_io PRIVATE util)
target_link_libraries(test_rig_loop PRIVATE util)
softgrip_gtest(test_rig_loop_scripted SOURCES test_rig_loop_scripted.cpp test_frame_admission.cpp DEPS softgrip_io)
target_link_libraries(test_rig_loop_scripted PRIVATE util)
