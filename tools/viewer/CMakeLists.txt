# The 3-D replay page of `utm view` (docs/viewer.md). C++ (library utm_viewer): FCD reading, the
# separation events of a replay, re-flying a sweep run, the scene from a scenario file and the
# self-contained HTML page. JavaScript (src/, three.js from the npm registry, package-lock.json):
# bundled here by esbuild into one script, ${PROJECT_BINARY_DIR}/viewer/viewer.js, which the
# page embeds. The bundle needs tools/viewer/node_modules (`npm ci`, run by
# tools/install-deps.sh); the build never downloads.
utm_library(utm_viewer tools/viewer)
target_link_libraries(utm_viewer PUBLIC utm_experiments nlohmann_json::nlohmann_json)

set(UTM_VIEWER_BUNDLE ${PROJECT_BINARY_DIR}/viewer/viewer.js)
target_compile_definitions(utm_viewer PRIVATE UTM_VIEWER_BUNDLE_PATH="${UTM_VIEWER_BUNDLE}")
set(esbuild ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
if(EXISTS ${esbuild})
  file(GLOB viewer_js CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  add_custom_command(
    OUTPUT ${UTM_VIEWER_BUNDLE}
    COMMAND ${esbuild} src/main.js --bundle --minify --format=iife --target=es2020
            --log-level=warning --outfile=${UTM_VIEWER_BUNDLE}
    DEPENDS ${viewer_js} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Bundling the viewer (three.js and tools/viewer/src) with esbuild")
  add_custom_target(utm_viewer_bundle ALL DEPENDS ${UTM_VIEWER_BUNDLE})
  install(FILES ${UTM_VIEWER_BUNDLE} DESTINATION share/utm/viewer)
else()
  message(STATUS "viewer: no tools/viewer/node_modules (run tools/install-deps.sh); `utm view` "
                 "reports the missing bundle")
endif()
