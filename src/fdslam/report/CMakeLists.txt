fdslam_module(report PUBLIC fdslam::core fdslam::io PRIVATE fdslam::eval nlohmann_json::nlohmann_json)

# three.js from npm (web/package.json; scripts/install_deps.sh runs `npm ci` there) and the page template
# are compiled into the library, so that report.html is one self-contained file (no network, no CDN).
set(three ${PROJECT_SOURCE_DIR}/web/node_modules/three)
set(page ${CMAKE_CURRENT_SOURCE_DIR}/report_page.html)
set(three_js ${three}/build/three.module.min.js)
set(orbit_js ${three}/examples/jsm/controls/OrbitControls.js)
set(assets ${page} ${three_js} ${orbit_js})
foreach(asset ${assets})
  if(NOT EXISTS ${asset})
    message(FATAL_ERROR "${asset} not found: run scripts/install_deps.sh (it installs three.js with npm ci in web/)")
  endif()
endforeach()
set(generated ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(
  OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated}
          -DASSETS=page=${page},three=${three_js},orbit_controls=${orbit_js}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report page and three.js"
  VERBATIM)
target_sources(fdslam_report PRIVATE ${generated})
