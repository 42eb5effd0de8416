# The browser build (scripts/build-web: emcmake cmake -S . -B build-web).
# Included by the top-level CMakeLists.txt when the compiler is Emscripten's:
# it builds core/ (pbcore, through core/CMakeLists.txt itself, so the built-in
# scenes are embedded the same way) and the page in web/, nothing else.
#
# core/ links Eigen, OpenMP and toml++. Emscripten searches none of the system
# include folders, and adding /usr/include would put glibc's headers before
# its own, so each library gets a folder of its own here:
# - Eigen: /usr/include/eigen3 holds Eigen alone.
# - toml++: a folder in the build tree with a link to /usr/include/toml++,
#   used header-only (Debian's shared library is for the native build).
# - OpenMP: none. The WASM build is single-threaded; core/parallel.hpp runs
#   every loop as one range without _OPENMP, which is what the native build
#   does below kParallelMin particles or with --threads 1, and its results do
#   not depend on the thread count anyway.

find_path(PB_EIGEN_INCLUDE signature_of_eigen3_matrix_library
          PATHS /usr/include/eigen3 /usr/local/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
find_path(PB_TOML_INCLUDE toml++/toml.h PATHS /usr/include /usr/local/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)

add_library(Eigen3::Eigen INTERFACE IMPORTED)
target_include_directories(Eigen3::Eigen SYSTEM INTERFACE ${PB_EIGEN_INCLUDE})

set(PB_TOML_ONLY ${CMAKE_BINARY_DIR}/toml-include)
file(MAKE_DIRECTORY ${PB_TOML_ONLY})
file(CREATE_LINK ${PB_TOML_INCLUDE}/toml++ ${PB_TOML_ONLY}/toml++ SYMBOLIC)
add_library(tomlplusplus::tomlplusplus INTERFACE IMPORTED)
target_include_directories(tomlplusplus::tomlplusplus SYSTEM INTERFACE ${PB_TOML_ONLY})

add_library(OpenMP::OpenMP_CXX INTERFACE IMPORTED)

# Scene errors are C++ exceptions (SceneError) caught by the page's binding:
# WebAssembly's own exception handling (no cost on the path that does not throw).
add_compile_options(-fwasm-exceptions)
add_link_options(-fwasm-exceptions)

add_subdirectory(core)
add_subdirectory(web)
