# The particlebox program: command line, headless runs, sweeps, benchmarks and
# (when SDL2 is found) the window.
file(GLOB PB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(particlebox ${PB_APP_SOURCES})
target_link_libraries(particlebox PRIVATE pbcore CLI11::CLI11)
if(TARGET pbrender)
  target_link_libraries(particlebox PRIVATE pbrender)
  target_compile_definitions(particlebox PRIVATE PARTICLEBOX_HAVE_RENDER=1)
endif()
