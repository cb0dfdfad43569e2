# softgrip-rig and softgrip-virtual-rig. They read the rig's TOML config with toml++
# (Debian: libtomlplusplus-dev); without it the apps and their tests are skipped, so that
# `pip install .` needs nothing but a compiler.
find_package(tomlplusplus QUIET)
if(NOT tomlplusplus_FOUND)
  message(STATUS "softgrip: toml++ not found (apt-get install libtomlplusplus-dev): "
                 "skipping softgrip-rig, softgrip-virtual-rig and their tests")
  return()
endif()
if(NOT TARGET softgrip_rt OR NOT TARGET softgrip_plant OR NOT TARGET softgrip_control)
  message(STATUS "softgrip: rt, plant or control layer missing: skipping the rig apps")
  return()
endif()

add_library(softgrip_rigapp STATIC rig_config.cpp rig_setup.cpp gripper_setup.cpp tip_sender.cpp tip_path_csv.cpp json_value.cpp params_file.cpp)
target_include_directories(softgrip_rigapp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softgrip_rigapp PUBLIC softgrip_rt softgrip_control softgrip_plant tomlplusplus::tomlplusplus)
target_compile_options(softgrip_rigapp PRIVATE -Wall -Wextra -Wpedantic)

add_executable(softgrip-rig softgrip_rig.cpp)
target_link_libraries(softgrip-rig PRIVATE softgrip_rigapp util)
add_executable(softgrip-virtual-rig softgrip_virtual_rig.cpp)
target_link_libraries(softgrip-virtual-rig PRIVATE softgrip_rigapp util)
foreach(app softgrip-rig softgrip-virtual-rig)
  target_compile_options(${app} PRIVATE -Wall -Wextra -Wpedantic)
  # In a wheel (scikit-build-core, wheel.install-dir = softgrip) they land in softgrip/bin,
  # where softgrip's Python tests and tools find them.
  install(TARGETS ${app} RUNTIME DESTINATION bin)
endforeach()
set(SOFTGRIP_APPS_BUILT ON CACHE INTERNAL "rig apps are built")
