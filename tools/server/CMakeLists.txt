# The HTTP server behind `sinew serve` (docs/web-api.md): cpp-httplib and
# nlohmann-json from Debian, tinyxml2 for the .vtp meshes.
# Debian's cpp-httplib is a compiled library built with OpenSSL, zlib and
# Brotli support: its users must define the same macros (its pkg-config file
# says so). Without pkg-config, find it by hand with those macros.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CPPHTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(TARGET PkgConfig::CPPHTTPLIB)
  add_library(sinew_httplib INTERFACE)
  target_link_libraries(sinew_httplib INTERFACE PkgConfig::CPPHTTPLIB)
else()
  find_path(CPPHTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
  find_library(CPPHTTPLIB_LIBRARY NAMES cpp-httplib httplib REQUIRED)
  add_library(sinew_httplib INTERFACE)
  target_include_directories(sinew_httplib INTERFACE ${CPPHTTPLIB_INCLUDE_DIR})
  target_link_libraries(sinew_httplib INTERFACE ${CPPHTTPLIB_LIBRARY} Threads::Threads)
  target_compile_definitions(sinew_httplib INTERFACE
    CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT)
endif()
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
  marker_endpoints.cpp
  vtp_reader.cpp
  mesh_geometry.cpp
  mesh_cache.cpp
  mesh_endpoints.cpp
  static_files.cpp
  router.cpp)
target_include_directories(sinew_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_server PUBLIC sinew_engine sinew_surgery_plan_reader sinew_httplib
  nlohmann_json::nlohmann_json PRIVATE tinyxml2::tinyxml2)
