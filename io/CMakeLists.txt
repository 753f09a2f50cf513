# The viewer page inlines three.js from Debian's libjs-three (scripts/install-deps.sh installs it), so that the page
# needs no network when it is opened.
find_file(STRATA_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(STRATA_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
          NO_DEFAULT_PATH)
if(NOT STRATA_THREE_JS OR NOT STRATA_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found under /usr/share/javascript/three: install Debian's libjs-three")
endif()
set(viewer_assets ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
set(viewer_files ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
                 ${STRATA_THREE_JS} ${STRATA_ORBIT_CONTROLS_JS})
add_custom_command(
  OUTPUT ${viewer_assets}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${viewer_assets} -DNAMESPACE=strata::viewer_assets -DHEADER=viewer_assets.h
          "-DASSETS=page=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html;viewerScript=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js;three=${STRATA_THREE_JS};orbitControls=${STRATA_ORBIT_CONTROLS_JS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${viewer_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the viewer page and three.js"
  VERBATIM)

strata_add_library(io SOURCES
  src/g2o.cpp
  src/scene_graph_json.cpp
  src/scene_graph_dot.cpp
  src/scene_graph_viewer.cpp
  ${viewer_assets})
target_include_directories(strata_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_io PUBLIC strata::graph PRIVATE nlohmann_json::nlohmann_json)
