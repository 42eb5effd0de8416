# Off-screen and on-screen OpenGL 3.3 core drawing of a core state and of
# plots: pbrender. GL functions come from the current context through our own
# loader (gl_loader.hpp), never from libGL, so the same code runs under OSMesa
# and SDL. No SDL here.
pkg_check_modules(PB_OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(PB_IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(PB_STB REQUIRED IMPORTED_TARGET stb)
if(NOT PB_OSMESA_FOUND)
  message(FATAL_ERROR "OSMesa not found (Debian: libosmesa6-dev). "
                      "Configure with -DPARTICLEBOX_BUILD_RENDER=OFF to build without the renderer.")
endif()

file(GLOB PB_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pbrender STATIC ${PB_RENDER_SOURCES})
target_include_directories(pbrender PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pbrender
  PUBLIC pbcore PkgConfig::PB_IMGUI
  PRIVATE PkgConfig::PB_OSMESA PkgConfig::PB_STB)
