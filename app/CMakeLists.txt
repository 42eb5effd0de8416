# The particlebox program: command line, headless runs, sweeps, benchmarks and
# (when SDL2 is found) the window.
# app/cli: option parsing and printing of every subcommand, and the study figures;
# app/gui: the window. Runs, sweeps and the trade-off are in studies/ (pbstudies).
file(GLOB PB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
file(GLOB PB_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)

# The window (app/gui/): SDL2 (pkg-config sdl2) + Dear ImGui (libimgui's
# SDL2 platform backend, reached through pbrender's imgui) + pbrender.
pkg_check_modules(PB_SDL2 IMPORTED_TARGET sdl2)
set(PB_HAVE_GUI OFF)
if(TARGET pbrender AND PB_SDL2_FOUND)
  set(PB_HAVE_GUI ON)
  list(APPEND PB_APP_SOURCES ${PB_GUI_SOURCES})
else()
  message(STATUS "particlebox: building without the window (needs SDL2 and the renderer)")
endif()

add_executable(particlebox ${PB_APP_SOURCES})
target_link_libraries(particlebox PRIVATE pbstudies pbcore CLI11::CLI11)
if(TARGET pbrender)
  target_link_libraries(particlebox PRIVATE pbrender)
  target_compile_definitions(particlebox PRIVATE PARTICLEBOX_HAVE_RENDER=1)
endif()
target_compile_definitions(particlebox PRIVATE PARTICLEBOX_VERSION="${PROJECT_VERSION}")
set(PB_HAVE_GUI ${PB_HAVE_GUI} PARENT_SCOPE)  # tests/ adds the gui test when ON
if(PB_HAVE_GUI)
  target_link_libraries(particlebox PRIVATE PkgConfig::PB_SDL2)
  target_compile_definitions(particlebox PRIVATE PARTICLEBOX_HAVE_GUI=1)
endif()
