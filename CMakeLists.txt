# softgrip: C++ core (model, plant, controllers, rig IO), Python bindings, rig executables.
# Standalone:   cmake -S . -B build && cmake --build build && ctest --test-dir build
# Python:       pip install .   (scikit-build-core drives this file with SKBUILD=ON)
cmake_minimum_required(VERSION 3.18)
project(softgrip VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(SKBUILD)
  set(_default_tests OFF)
  set(_default_python ON)
else()
  set(_default_tests ON)
  set(_default_python OFF)
endif()
option(SOFTGRIP_BUILD_TESTS "Build the GoogleTest suite" ${_default_tests})
option(SOFTGRIP_BUILD_PYTHON "Build the pybind11 module softgrip._core" ${_default_python})
option(SOFTGRIP_BUILD_APPS "Build softgrip-rig and softgrip-virtual-rig" ON)
option(SOFTGRIP_BUILD_BENCH "Build the C++ benchmarks" ${_default_tests})
option(SOFTGRIP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(SOFTGRIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Python is needed for the module and, when no Eigen is installed, to locate the
# cmeel-eigen wheel (scikit-build-core does not put the cmeel prefix on the path).
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(Eigen3 3.3 CONFIG QUIET)
if(NOT Eigen3_FOUND AND Python_EXECUTABLE)
  execute_process(COMMAND ${Python_EXECUTABLE} -m cmeel cmake
                  OUTPUT_VARIABLE _cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _cmeel_rc ERROR_QUIET)
  if(_cmeel_rc EQUAL 0)
    find_package(Eigen3 3.3 CONFIG REQUIRED HINTS "${_cmeel_prefix}")
  endif()
endif()
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 not found: install libeigen3-dev or `pip install cmeel-eigen`.")
endif()

# The board's C codec first: the io layer wraps it (one codec for host and firmware).
add_subdirectory(firmware)
add_subdirectory(cpp)

if(SOFTGRIP_BUILD_APPS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

if(SOFTGRIP_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

if(SOFTGRIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(SOFTGRIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
