# `sinew serve` in-process on a free loopback port, spoken to with httplib::Client.
sinew_add_test(server_test integration server_api_test.cpp server_bad_request_test.cpp server_diagnostics_test.cpp
               server_fixture.cpp session_edit_test.cpp
               ../support/plugins.cpp)
target_link_libraries(server_test PRIVATE sinew_server)
add_dependencies(server_test sinew_plugin_yaml sinew_plugin_zajac sinew_plugin_osim sinew_plugin_millard2012)
sinew_add_test(serve_cli_test integration serve_cli_test.cpp)
target_link_libraries(serve_cli_test PRIVATE sinew_server)  # for its httplib
add_dependencies(serve_cli_test sinew)
