softgrip_gtest(test_rt SOURCES test_safety.cpp DEPS softgrip_rt)
# Own executable: it interposes malloc to count allocations (heap_allocations.hpp).
softgrip_gtest(test_rig_loop SERIAL SOURCES test_rig_loop.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_rt softgrip_control)
target_link_libraries(test_rig_loop PRIVATE util)
softgrip_gtest(test_rig_loop_scripted SOURCES test_rig_loop_scripted.cpp test_rig_loop_tip.cpp test_rig_loop_gripper.cpp test_frame_admission.cpp DEPS softgrip_rt)
target_link_libraries(test_rig_loop_scripted PRIVATE util)
# Own executable: the real-time discipline (syscalls by seccomp, heap by the interposed malloc).
softgrip_gtest(test_rt_discipline SERIAL SOURCES test_rt_discipline.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  ${SOFTGRIP_TEST_SYSCALL_COUNTER} DEPS softgrip_rt softgrip_control)
target_link_libraries(test_rt_discipline PRIVATE util)
# The gripper run reading both fingers' tips from a real UDP tip stream.
softgrip_gtest(test_rig_loop_gripper_tips SOURCES test_rig_loop_gripper_tips.cpp DEPS softgrip_rt softgrip_control)
