find_package(GTest REQUIRED)
include(GoogleTest)

# softgrip_gtest(NAME [SERIAL] SOURCES... DEPS...): one test executable, its cases registered
# in CTest. SERIAL: timing-sensitive cases (real-time loop) that must not share the CPUs with
# other tests under `ctest -j`.
function(softgrip_gtest name)
  cmake_parse_arguments(T "SERIAL" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main)
  if(T_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The one heap-allocation detector (heap_allocations.hpp): add this source to every test
# executable that checks "allocates nothing"; it interposes malloc for that executable.
set(SOFTGRIP_TEST_HEAP_ALLOCATIONS ${CMAKE_CURRENT_SOURCE_DIR}/heap_allocations.cpp)
softgrip_gtest(test_heap_allocations
  SOURCES test_heap_allocations.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS} DEPS softgrip_model)

# The one system-call counter (syscall_counter.hpp: seccomp user notification): add this
# source to every test executable that checks "makes only the system calls the design allows".
set(SOFTGRIP_TEST_SYSCALL_COUNTER ${CMAKE_CURRENT_SOURCE_DIR}/syscall_counter.cpp)
softgrip_gtest(test_syscall_counter SOURCES test_syscall_counter.cpp ${SOFTGRIP_TEST_SYSCALL_COUNTER})

foreach(layer core model plant control io rt apps firmware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
