# The include check must fail on a fixture with an upward include and a
# relative one, naming file, line and arrow.
cmake_minimum_required(VERSION 3.16)
execute_process(COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${FIXTURE_DIR} -DFLOORS_FILE=${FLOORS_FILE}
                        -P ${CMAKE_CURRENT_LIST_DIR}/check_includes.cmake
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(out "${out}${err}")
if(result EQUAL 0)
  message(FATAL_ERROR "the include check passed a fixture with an upward include:\n${out}")
endif()
foreach(expected "model/climb.cpp:3: model -> \\? \\(#include \"../plugin/registry.h\"\\): a relative path"
                 "model/upward.h:6: model -> plugin \\(#include \"plugin/registry.h\"\\): 'plugin' \\(floor 6\\) is not a dependency of 'model' \\(floor 3\\)")
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "the include check's report lacks '${expected}':\n${out}")
  endif()
endforeach()
if(out MATCHES "spec/fine.h")
  message(FATAL_ERROR "the include check flagged a downward-only file:\n${out}")
endif()
message("the include check refuses the fixture's upward and relative includes")
