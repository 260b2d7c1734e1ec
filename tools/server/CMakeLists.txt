# The HTTP server behind `sinew serve` (docs/web-api.md): cpp-httplib and
# nlohmann-json from Debian, tinyxml2 for the .vtp meshes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)

add_library(sinew_server STATIC
  http_error.cpp
  session_store.cpp
  model_json.cpp
  model_file.cpp
  session_endpoints.cpp
  pose_endpoint.cpp
  sweep_endpoint.cpp
  muscle_endpoints.cpp
  joint_endpoints.cpp
  surgery_endpoints.cpp
  save_endpoints.cpp
  motion_endpoints.cpp
  vtp_reader.cpp
  mesh_geometry.cpp
  mesh_cache.cpp
  mesh_endpoints.cpp
  static_files.cpp
  router.cpp)
target_include_directories(sinew_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_server PUBLIC sinew_engine PkgConfig::CPPHTTPLIB nlohmann_json::nlohmann_json
  PRIVATE tinyxml2::tinyxml2)
