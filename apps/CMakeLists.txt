# softgrip-rig and softgrip-virtual-rig. They read the rig's TOML config with toml++: a system
# toml++ 3.x (Debian: libtomlplusplus-dev) when CMake finds one, else the copy vendored in
# third_party/tomlplusplus (header-only, unmodified), so the apps and their tests are always
# built, and `pip install .` installs them into softgrip/bin with nothing but a compiler.
# -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON forces the vendored copy (scripts/run_tests.sh).
if(NOT TARGET softgrip_rt OR NOT TARGET softgrip_plant OR NOT TARGET softgrip_control)
  message(STATUS "softgrip: rt, plant or control layer missing: skipping the rig apps")
  return()
endif()

find_package(tomlplusplus 3 CONFIG QUIET)
if(tomlplusplus_FOUND)
  set(SOFTGRIP_TOMLPLUSPLUS "system" CACHE INTERNAL "which toml++ the rig apps use")
  message(STATUS "softgrip: toml++: system ${tomlplusplus_VERSION} (${tomlplusplus_DIR})")
else()
  set(_vendored_toml ${PROJECT_SOURCE_DIR}/third_party/tomlplusplus)
  if(NOT TARGET tomlplusplus::tomlplusplus)
    add_library(softgrip_vendored_tomlplusplus INTERFACE)
    # SYSTEM: the project's -Wall -Wextra -Wpedantic do not apply to the vendored headers.
    target_include_directories(softgrip_vendored_tomlplusplus SYSTEM INTERFACE ${_vendored_toml}/include)
    target_compile_features(softgrip_vendored_tomlplusplus INTERFACE cxx_std_17)
    add_library(tomlplusplus::tomlplusplus ALIAS softgrip_vendored_tomlplusplus)
  endif()
  set(SOFTGRIP_TOMLPLUSPLUS "vendored" CACHE INTERNAL "which toml++ the rig apps use")
  message(STATUS "softgrip: toml++: vendored 3.3.0 (${_vendored_toml})")
endif()

add_library(softgrip_rigapp STATIC rig_config.cpp rig_setup.cpp gripper_setup.cpp hand_setup.cpp tip_sender.cpp tip_path_csv.cpp json_value.cpp params_file.cpp)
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

# The apps' --version prints the version of this build: in a wheel the package's own
# (pyproject.toml, via scikit-build-core), else CMakeLists.txt project(); `softgrip doctor`
# compares it with the Python package's to catch apps left over from another build.
set(_softgrip_app_version "${PROJECT_VERSION}")
if(DEFINED SKBUILD_PROJECT_VERSION_FULL)
  set(_softgrip_app_version "${SKBUILD_PROJECT_VERSION_FULL}")
elseif(DEFINED SKBUILD_PROJECT_VERSION)
  set(_softgrip_app_version "${SKBUILD_PROJECT_VERSION}")
endif()
foreach(app softgrip-rig softgrip-virtual-rig)
  target_compile_definitions(${app} PRIVATE SOFTGRIP_VERSION="${_softgrip_app_version}")
endforeach()
