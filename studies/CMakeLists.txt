# Studies: runs as data, the run-directory writer, sweeps, statistics, the
# speed/accuracy trade-off and the one executor that runs them in parallel.
# Between core and app: links pbcore only (no renderer, no command line, no
# printing except through the callbacks a caller passes).
file(GLOB PB_STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pbstudies STATIC ${PB_STUDIES_SOURCES})
target_link_libraries(pbstudies PUBLIC pbcore)
find_package(Threads REQUIRED)
target_link_libraries(pbstudies PUBLIC Threads::Threads)
