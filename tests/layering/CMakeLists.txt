# The engine's floors (engine/CMakeLists.txt, docs/architecture.md). The first three are
# checked without building anything: the include graph against the table, the check
# itself on a fixture that breaks it, and the compiler's view of each floor.
add_test(NAME layering_include_graph
         COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${PROJECT_SOURCE_DIR}/engine -DFLOORS_FILE=${SINEW_FLOORS_FILE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME layering_include_check_refuses_upward_includes
         COMMAND ${CMAKE_COMMAND} -DFIXTURE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/fixture -DFLOORS_FILE=${SINEW_FLOORS_FILE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_selftest.cmake)
add_test(NAME layering_upward_include_fails_to_compile
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DENGINE_DIR=${PROJECT_SOURCE_DIR}/engine
                 -DFLOORS_FILE=${SINEW_FLOORS_FILE} -DFLOORS_DIR=${SINEW_FLOORS_INCLUDE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/probes -P ${CMAKE_CURRENT_SOURCE_DIR}/probe_floors.cmake)
set_tests_properties(layering_include_graph layering_include_check_refuses_upward_includes
                     layering_upward_include_fails_to_compile PROPERTIES LABELS unit)
# The same for the link graph, over the built objects of sinew_engine.
find_program(SINEW_CXXFILT c++filt)
add_test(NAME layering_link_graph
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DCXXFILT=${SINEW_CXXFILT} -DOBJECT_DIR=${PROJECT_BINARY_DIR}/engine/CMakeFiles
                 -DFLOORS_FILE=${SINEW_FLOORS_FILE} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_links.cmake)
add_test(NAME layering_link_check_refuses_calls_up_a_floor
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DCXXFILT=${SINEW_CXXFILT} -DOBJECT_DIR=${PROJECT_BINARY_DIR}/engine/CMakeFiles
                 -DFLOORS_FILE=${SINEW_FLOORS_FILE} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_links_selftest.cmake)
set_tests_properties(layering_link_graph layering_link_check_refuses_calls_up_a_floor PROPERTIES LABELS unit)
