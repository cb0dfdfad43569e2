# The board firmware's protocol logic (firmware/core/sg_board.c) on the host, behind a
# recording hardware layer, spoken to by the host's own codec (softgrip_io).
softgrip_gtest(test_board_logic SOURCES test_board_logic.cpp DEPS softgrip_board_logic softgrip_io)
