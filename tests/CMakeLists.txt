# doctest suites, one executable per module; each file in a folder joins its
# module's suite. ctest runs each suite as one test.
find_package(doctest REQUIRED)
include(doctest)

file(GLOB PB_TEST_CORE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(test_core main.cpp ${PB_TEST_CORE})
target_link_libraries(test_core PRIVATE pbcore doctest::doctest)
target_compile_definitions(test_core PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME core COMMAND test_core)
# the soak test: random scenes for PB_SOAK_PARTICLE_STEPS particle-steps; not in
# the default suite (scripts/test runs ctest -LE soak), CI runs it small
add_test(NAME soak COMMAND test_core -tc=soak* --no-skip)
set_tests_properties(soak PROPERTIES LABELS soak)

# The studies library in process: axes, statistics, sweeps, cancellation.
file(GLOB PB_TEST_STUDIES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studies/*.cpp)
add_executable(test_studies main.cpp ${PB_TEST_STUDIES})
target_link_libraries(test_studies PRIVATE pbstudies pbcore doctest::doctest)
add_test(NAME studies COMMAND test_studies)

if(TARGET pbrender)
  file(GLOB PB_TEST_RENDER CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
  if(PB_TEST_RENDER)
    add_executable(test_render main.cpp ${PB_TEST_RENDER})
    target_link_libraries(test_render PRIVATE pbrender pbcore doctest::doctest)
    add_test(NAME render COMMAND test_render)
  endif()
endif()

# App tests drive the real particlebox binary (path passed in the environment).
file(GLOB PB_TEST_APP CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
if(PB_TEST_APP)
  add_executable(test_app main.cpp ${PB_TEST_APP})
  target_link_libraries(test_app PRIVATE pbcore doctest::doctest)
  add_test(NAME app COMMAND test_app)
  set_tests_properties(app PROPERTIES ENVIRONMENT
    "PARTICLEBOX_BIN=$<TARGET_FILE:particlebox>;PARTICLEBOX_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  add_dependencies(test_app particlebox)
endif()

# The window under Xvfb, driven by xdotool (tests/gui/test_gui.sh); gui_check
# reads its screenshots and state dumps.
if(TARGET pbrender AND PB_HAVE_GUI)
  add_executable(gui_check gui/gui_check.cpp)
  target_link_libraries(gui_check PRIVATE pbrender pbcore)
  add_test(NAME gui COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gui/test_gui.sh $<TARGET_FILE:particlebox> $<TARGET_FILE:gui_check>)
  set_tests_properties(gui PROPERTIES TIMEOUT 240)
endif()

# The browser build (web/, tests/web/run.sh): builds build-web with Emscripten,
# runs the WASM core against this build's particlebox bit for bit and the page
# in headless chromium; skipped with one line (exit 77) when emscripten, node
# or chromium is missing.
# ctest shows a skipped test's name only, so the reason is also said here
# (stderr, which scripts/build shows).
find_program(PB_EMCMAKE emcmake)
find_program(PB_NODE node)
find_program(PB_NPM npm)
set(PB_WEB_MISSING "")
foreach(tool IN ITEMS EMCMAKE NODE NPM)
  if(NOT PB_${tool})
    string(TOLOWER ${tool} name)
    list(APPEND PB_WEB_MISSING ${name})
  endif()
endforeach()
if(NOT EXISTS /usr/bin/chromium AND NOT DEFINED ENV{CHROMIUM})
  list(APPEND PB_WEB_MISSING chromium)
endif()
if(PB_WEB_MISSING)
  string(REPLACE ";" ", " PB_WEB_MISSING "${PB_WEB_MISSING}")
  message(NOTICE "web test skipped: ${PB_WEB_MISSING} not installed (scripts/install-deps installs them)")
endif()
add_test(NAME web COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/run.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:particlebox>)
# Alone: it builds with every core and measures frame rates, and other
# suites time signals against their runs.
set_tests_properties(web PROPERTIES LABELS web SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
