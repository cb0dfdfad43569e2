# One static library per layer; each layer's folder lists its own sources.
# Layers (docs/architecture.md): core <- model <- plant, control; core <- io <- rt (rt also
# uses control's headers).
set(SOFTGRIP_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)

# core: headers only (the Eigen aliases and the rules every layer shares).
add_library(softgrip_core INTERFACE)
target_include_directories(softgrip_core INTERFACE ${SOFTGRIP_INCLUDE_DIR})
target_link_libraries(softgrip_core INTERFACE Eigen3::Eigen)

function(softgrip_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  add_library(softgrip_${name} STATIC ${L_SOURCES})
  target_include_directories(softgrip_${name} PUBLIC ${SOFTGRIP_INCLUDE_DIR})
  target_link_libraries(softgrip_${name} PUBLIC Eigen3::Eigen ${L_DEPS})
  target_compile_options(softgrip_${name} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

foreach(layer model plant control io rt)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
