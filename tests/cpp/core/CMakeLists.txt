softgrip_gtest(test_core SOURCES test_core.cpp DEPS softgrip_core)
