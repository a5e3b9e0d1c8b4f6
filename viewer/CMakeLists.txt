# Module viewer: the 3-D plan viewer page (dvr view; docs/viewer.md). Its script is three.js and
# the player (web/src/viewer.js), bundled by esbuild (web/build.mjs) and embedded into the
# library at build time; both come from npm (web/package.json, pinned by web/package-lock.json,
# installed by `npm ci` in web/, which scripts/setup.sh runs). Nothing is fetched at configure or
# build time: without Node.js or web/node_modules the library builds with no script and
# `dvr view` says how to get one.
set(DVR_VIEWER_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
find_program(DVR_NODE NAMES node nodejs)
if(DVR_NODE AND EXISTS ${DVR_VIEWER_WEB}/node_modules/three/package.json
   AND EXISTS ${DVR_VIEWER_WEB}/node_modules/esbuild/package.json)
  set(DVR_VIEWER_AVAILABLE ON)
  set(bundle ${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js)
  set(assets ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc)
  file(GLOB_RECURSE viewer_sources CONFIGURE_DEPENDS ${DVR_VIEWER_WEB}/src/*.js)
  add_custom_command(OUTPUT ${bundle}
    COMMAND ${DVR_NODE} ${DVR_VIEWER_WEB}/build.mjs ${bundle}
    DEPENDS ${viewer_sources} ${DVR_VIEWER_WEB}/build.mjs ${DVR_VIEWER_WEB}/package-lock.json
            ${DVR_VIEWER_WEB}/node_modules/three/package.json
    COMMENT "Bundling the viewer script (three.js + web/src/viewer.js)"
    VERBATIM)
  add_custom_command(OUTPUT ${assets}
    COMMAND ${CMAKE_COMMAND} -DSCRIPT=${bundle} -DSTYLE=${DVR_VIEWER_WEB}/src/viewer.css -DOUT=${assets}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    DEPENDS ${bundle} ${DVR_VIEWER_WEB}/src/viewer.css ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    COMMENT "Embedding the viewer script"
    VERBATIM)
  message(STATUS "dvr view: three.js from ${DVR_VIEWER_WEB}/node_modules")
else()
  set(DVR_VIEWER_AVAILABLE OFF)
  set(assets ${CMAKE_CURRENT_SOURCE_DIR}/no_assets.cc)
  message(STATUS "dvr view: unavailable (needs Node.js and `npm ci` in ${DVR_VIEWER_WEB})")
endif()
set(DVR_VIEWER_AVAILABLE ${DVR_VIEWER_AVAILABLE} PARENT_SCOPE)

dvr_library(dvr_viewer
  SOURCES
    page.cc
    ${assets}
  PUBLIC_DEPS dvr_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
