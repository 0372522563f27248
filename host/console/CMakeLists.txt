# skillsynth_host_console: the operator console's web server (civetweb from
# Debian, WebSockets) with the page of www/ compiled in, and the pure parts of
# its logic (who steers, the rate-limited sliders). The DDS side is in cli/.
# libcivetweb-dev (scripts/setup). Not its CMake config: Debian's names
# /usr/bin/civetweb from the separate `civetweb` package and fails without it.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
set(_www index.html console.js console.css)
set(_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/console_assets.cpp)
set(_www_files)
foreach(f ${_www})
  list(APPEND _www_files ${CMAKE_CURRENT_SOURCE_DIR}/www/${f})
endforeach()
add_custom_command(
  OUTPUT ${_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_assets_cpp} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/www
          "-DFILES=${_www}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_www_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the console page" VERBATIM)
add_library(skillsynth_host_console STATIC src/web_server.cpp src/tape_session.cpp ${_assets_cpp})
target_include_directories(skillsynth_host_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(skillsynth_host_console SYSTEM PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(skillsynth_host_console PRIVATE ${CIVETWEB_LIBRARY})
target_link_libraries(skillsynth_host_console PUBLIC skillsynth_host_traj skillsynth_host_common
                      skillsynth_hal nlohmann_json::nlohmann_json)
skillsynth_target(skillsynth_host_console)
