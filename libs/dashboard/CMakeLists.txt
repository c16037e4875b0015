# The emission monitor's web dashboard: HTTP (Debian's cpp-httplib, which Debian builds as a
# shared library: its pkg-config flags must match how that was compiled) on its own threads, JSON and Prometheus views of the monitor's live frames and of its SQLite log, and the
# page itself, compiled in from services/emission_monitor/web.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(web_dir ${CMAKE_SOURCE_DIR}/services/emission_monitor/web)
file(GLOB_RECURSE web_files CONFIGURE_DEPENDS ${web_dir}/*)
set(web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${web_cpp}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${web_dir} -DOUTPUT=${web_cpp} -P
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "Embedding the dashboard page")

add_library(eco_dashboard dashboard_server.cpp idm_baseline.cpp json_view.cpp prometheus.cpp
                          web_assets.cpp ${web_cpp})
target_include_directories(eco_dashboard PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_dashboard PUBLIC eco_fleet_monitor eco_common nlohmann_json::nlohmann_json
                                           Threads::Threads PRIVATE PkgConfig::HTTPLIB)
