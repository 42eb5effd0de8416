# The Python module: build/python/particlebox/ (the package: __init__.py, the
# type stub, and the compiled _core). Built when pybind11's CMake config is
# found (Debian: python3-pybind11); `scripts/python` runs Python with it, and
# `pip install .` (setup.py) builds this same target.
option(PARTICLEBOX_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(NOT PARTICLEBOX_BUILD_PYTHON OR PARTICLEBOX_SANITIZE)
  return()  # an ASan-built extension cannot be loaded into a plain python3
endif()

# Debian's python3 is the one python3-numpy and python3-pybind11 are for; a
# python3 earlier on PATH (pyenv, a venv) would give an extension numpy is
# missing from. -DPython_EXECUTABLE=... chooses another one (setup.py does).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "particlebox: building without the Python module (needs python3-dev and python3-pybind11)")
  return()
endif()
message(STATUS "particlebox: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(PB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE PATH "where the particlebox package is put")
file(GLOB PB_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(particlebox_core MODULE NO_EXTRAS ${PB_PYTHON_SOURCES})  # NO_EXTRAS: no LTO, as the libraries
# the static libraries end up in a shared object
set_target_properties(pbcore pbstudies PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(particlebox_core PRIVATE pbstudies pbcore)
if(TARGET pbrender)
  set_target_properties(pbrender PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(particlebox_core PRIVATE pbrender)
  target_compile_definitions(particlebox_core PRIVATE PARTICLEBOX_HAVE_RENDER=1)
endif()
set_target_properties(particlebox_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PB_PYTHON_DIR}/particlebox)

# the pure-Python half of the package beside the extension
set(PB_PYTHON_FILES __init__.py _core.pyi py.typed)
foreach(f IN LISTS PB_PYTHON_FILES)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/particlebox/${f} ${PB_PYTHON_DIR}/particlebox/${f} COPYONLY)
endforeach()
# scripts/python and the tests use the interpreter the module was built for
file(WRITE ${PB_PYTHON_DIR}/python-executable "${Python_EXECUTABLE}\n")

if(PARTICLEBOX_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE PB_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(PB_PYTEST_MISSING)
    message(STATUS "particlebox: the Python tests need python3-pytest and python3-numpy (scripts/install-deps)")
  else()
    add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
    set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
      "PYTHONPATH=${PB_PYTHON_DIR};PARTICLEBOX_BIN=$<TARGET_FILE:particlebox>;PARTICLEBOX_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
