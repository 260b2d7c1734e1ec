# The engine's floors (engine/CMakeLists.txt, docs/architecture.md), checked
# without building anything: the include graph against the table, the check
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
