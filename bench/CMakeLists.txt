# C++ benchmarks: plain executables that print medians (not CTest tests).
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # tests/cpp: bench_rig_loop runs the loop tests' board fixture (rt/loop_fixture.hpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/cpp)
  target_link_libraries(${name} PRIVATE softgrip_model)
  foreach(layer plant control io rt)
    if(TARGET softgrip_${layer})
      target_link_libraries(${name} PRIVATE softgrip_${layer})
    endif()
  endforeach()
endforeach()

# The profiling driver (bench/profile_runs.py runs it under callgrind): one simulated run per
# invocation, its top-level functions kept out of line so that the profile can tell them apart.
if(TARGET softgrip_plant AND TARGET softgrip_control)
  add_executable(profile_runs ${CMAKE_CURRENT_SOURCE_DIR}/profile_runs.cpp)
  target_link_libraries(profile_runs PRIVATE softgrip_model softgrip_plant softgrip_control)
endif()
