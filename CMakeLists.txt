cmake_minimum_required(VERSION 3.20)
project(particlebox VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Bit-for-bit reproducible arithmetic: no fused multiply-add contraction, no
# fast-math. -O2 keeps -O3's vectoriser reordering out of the question.
add_compile_options(-Wall -Wextra -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(PARTICLEBOX_VALIDATE "Heavier run-time validation in core (finite values, overlap bound)" OFF)
option(PARTICLEBOX_BUILD_RENDER "Build the OpenGL renderer (needs OSMesa)" ON)
option(PARTICLEBOX_BUILD_TESTS "Build the doctest suites" ON)
option(PARTICLEBOX_FUZZ "Build the scene-file fuzzer (clang: libFuzzer, ASan, UBSan)" OFF)
option(PARTICLEBOX_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PARTICLEBOX_SANITIZE OR PARTICLEBOX_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The browser build (scripts/build-web configures with Emscripten): core/ and
# web/ only.
if(EMSCRIPTEN)
  include(web/emscripten.cmake)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)

add_subdirectory(core)
if(PARTICLEBOX_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(studies)
if(PARTICLEBOX_BUILD_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(app)

# `cmake --build build --target web`: the static site in build-web/site
# (scripts/build-web), offered when Emscripten is installed.
find_program(PB_EMCC emcc)
if(PB_EMCC)
  add_custom_target(web COMMAND ${CMAKE_SOURCE_DIR}/scripts/build-web USES_TERMINAL)
endif()

if(PARTICLEBOX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)  # after tests/: it registers the pytest suite with ctest
