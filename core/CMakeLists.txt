# The simulation. Links Eigen, OpenMP (and toml++ for scene files) only: no GL, no SDL.
file(GLOB PB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pbcore STATIC ${PB_CORE_SOURCES})
target_include_directories(pbcore PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pbcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
if(PARTICLEBOX_VALIDATE)
  target_compile_definitions(pbcore PUBLIC PARTICLEBOX_VALIDATE=1)
endif()

# Built-in scenes: this list (order kept) is the one place that names them.
# Each is assets/scenes/<name>.toml, embedded into pbcore at build time.
set(PB_BUILTIN_SCENES
  friction restitution report-original passive-forces particle-count fluid
  haff gas pile bounce
  silo hopper incline vibrated-bed conveyor couette simple-shear sediment
  taylor-green settling-cells channel shear-flow
  eos brazil-nut bidisperse)
set(PB_SCENE_DIR ${CMAKE_SOURCE_DIR}/assets/scenes)
set(PB_SCENE_FILES "")
foreach(name IN LISTS PB_BUILTIN_SCENES)
  list(APPEND PB_SCENE_FILES ${PB_SCENE_DIR}/${name}.toml)
endforeach()
string(REPLACE ";" "," PB_SCENE_ARG "${PB_BUILTIN_SCENES}")
set(PB_SCENES_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp)
add_custom_command(
  OUTPUT ${PB_SCENES_CPP}
  COMMAND ${CMAKE_COMMAND} -DSCENE_DIR=${PB_SCENE_DIR} -DSCENES=${PB_SCENE_ARG}
          -DOUTPUT=${PB_SCENES_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  DEPENDS ${PB_SCENE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  COMMENT "Embedding built-in scenes"
  VERBATIM)
target_sources(pbcore PRIVATE ${PB_SCENES_CPP})
