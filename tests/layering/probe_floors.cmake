# Shows with the compiler that each floor's include folder (engine/CMakeLists.txt)
# holds exactly its own folder and its dependencies: for every floor, one
# preprocessor run checks with __has_include which engine headers it can see;
# then an include that runs up a floor (model -> plugin) must fail to compile
# with "No such file", while the same header compiles from the plugin floor.
#   cmake -DCXX=<compiler> -DENGINE_DIR=<engine> -DFLOORS_FILE=... -DFLOORS_DIR=<build>/engine/floors
#         -DWORK_DIR=<scratch> -P probe_floors.cmake
cmake_minimum_required(VERSION 3.16)
include(${FLOORS_FILE})
file(MAKE_DIRECTORY ${WORK_DIR})

function(preprocess floor source result output)
  file(WRITE ${WORK_DIR}/probe_${floor}.cpp "${source}")
  execute_process(COMMAND ${CXX} -std=c++17 -E -I${FLOORS_DIR}/${floor} ${WORK_DIR}/probe_${floor}.cpp -o /dev/null
                  RESULT_VARIABLE r OUTPUT_VARIABLE o ERROR_VARIABLE e)
  set(${result} ${r} PARENT_SCOPE)
  set(${output} "${o}${e}" PARENT_SCOPE)
endfunction()

# One header per floor to look for.
foreach(floor IN LISTS SINEW_FLOORS)
  file(GLOB headers RELATIVE ${ENGINE_DIR} ${ENGINE_DIR}/${floor}/*.h)
  list(SORT headers)
  list(GET headers 0 header_${floor})
endforeach()

set(failures 0)
foreach(floor IN LISTS SINEW_FLOORS)
  set(source "")
  foreach(other IN LISTS SINEW_FLOORS)
    if(other IN_LIST SINEW_FLOOR_CLOSURE_${floor})
      string(APPEND source "#if !__has_include(\"${header_${other}}\")\n#error \"${floor} cannot see ${header_${other}}\"\n#endif\n")
    else()
      string(APPEND source "#if __has_include(\"${header_${other}}\")\n#error \"${floor} sees ${header_${other}} of floor ${other}, not a dependency\"\n#endif\n")
    endif()
  endforeach()
  preprocess(${floor} "${source}" result output)
  if(NOT result EQUAL 0)
    message("${output}")
    math(EXPR failures "${failures} + 1")
  endif()
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "${failures} floor(s) see the wrong folders")
endif()

set(upward "#include \"plugin/registry.h\"\n")
preprocess(model "${upward}" result output)
if(result EQUAL 0 OR NOT output MATCHES "plugin/registry.h: No such file")
  message(FATAL_ERROR "an include from the floor model up to plugin/registry.h did not fail as missing:\n${output}")
endif()
preprocess(plugin "${upward}" result output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "plugin/registry.h does not compile from its own floor:\n${output}")
endif()
list(LENGTH SINEW_FLOORS n)
message("each of the ${n} floors sees exactly its dependencies; model -> plugin fails to compile")
