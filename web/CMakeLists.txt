# The page (only in the Emscripten build, web/emscripten.cmake): the core as
# WebAssembly in particlebox.js (one file, the WASM inside, so index.html also
# works opened from disk) and the page's own files, all in build-web/site.
set(PB_SITE ${CMAKE_BINARY_DIR}/site)
add_executable(particlebox_web pb_web.cpp)
target_link_libraries(particlebox_web PRIVATE pbcore)
set_target_properties(particlebox_web PROPERTIES OUTPUT_NAME particlebox SUFFIX .js
                      RUNTIME_OUTPUT_DIRECTORY ${PB_SITE})
target_link_options(particlebox_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createParticlebox
                    -sALLOW_MEMORY_GROWTH=1 -sSINGLE_FILE=1 -sENVIRONMENT=web,node)

set(PB_PAGE_FILES index.html app.js plots.js style.css)
set(PB_PAGE_COPIES "")
foreach(f IN LISTS PB_PAGE_FILES)
  add_custom_command(OUTPUT ${PB_SITE}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PB_SITE}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND PB_PAGE_COPIES ${PB_SITE}/${f})
endforeach()
add_custom_target(web_page ALL DEPENDS ${PB_PAGE_COPIES})
