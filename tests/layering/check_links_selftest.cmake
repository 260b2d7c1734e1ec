# The link check must fail when a floor's objects call a floor it does not
# depend on: the same objects against a table in which analysis no longer sees
# assembly, whose Model muscle queries (numMuscles, muscleModel, ...) the
# analyses call.
cmake_minimum_required(VERSION 3.16)
include(${FLOORS_FILE})
list(REMOVE_ITEM SINEW_FLOOR_CLOSURE_analysis assembly)
set(table "set(SINEW_FLOORS \"${SINEW_FLOORS}\")\n")
foreach(floor IN LISTS SINEW_FLOORS)
  string(APPEND table "set(SINEW_FLOOR_LEVEL_${floor} ${SINEW_FLOOR_LEVEL_${floor}})\n"
                      "set(SINEW_FLOOR_DEPS_${floor} \"${SINEW_FLOOR_DEPS_${floor}}\")\n"
                      "set(SINEW_FLOOR_CLOSURE_${floor} \"${SINEW_FLOOR_CLOSURE_${floor}}\")\n")
endforeach()
file(WRITE ${WORK_DIR}/floors_without_assembly.cmake "${table}")
execute_process(COMMAND ${CMAKE_COMMAND} -DNM=${NM} -DCXXFILT=${CXXFILT} -DOBJECT_DIR=${OBJECT_DIR}
                        -DFLOORS_FILE=${WORK_DIR}/floors_without_assembly.cmake
                        -P ${CMAKE_CURRENT_LIST_DIR}/check_links.cmake
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(out "${out}${err}")
set(expected "sinew_analysis.dir/analysis/[a-z_]+.cpp.o: analysis -> assembly: needs sinew::Model::(numMuscles|muscleModel|muscleName)")
if(result EQUAL 0 OR NOT out MATCHES "${expected}")
  message(FATAL_ERROR "the link check did not report analysis -> assembly as '${expected}':\n${out}")
endif()
message("the link check refuses a call up a floor")
