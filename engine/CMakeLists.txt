# The engine, in floors (docs/architecture.md). Each folder is an OBJECT
# library whose only include folder is generated below: links to its own folder
# and to the folders of the floors it depends on, directly or through them. An
# include that runs up a floor (or sideways to an undeclared folder) therefore
# does not compile. All objects make one shared library, sinew_engine, which
# plugins, tools and tests link with the whole engine folder as include root.
#
#   floor  folder       depends on (directly)
set(SINEW_FLOOR_TABLE
  "0 spec"
  "1 util spec"
  "1 math spec"
  "2 table util"
  "2 motion math"
  "3 model math motion"
  "4 path model"
  "4 actuator model"
  "5 muscle path"
  "6 plugin muscle"
  "7 assembly plugin actuator"
  "8 analysis assembly table"
  "8 simulation assembly table"
  "9 surgery plugin"
  "9 inverse analysis motion"
  "10 scaling inverse")

set(floors_dir ${CMAKE_CURRENT_BINARY_DIR}/floors)
set(table_file "")
set(SINEW_FLOORS "")
foreach(row IN LISTS SINEW_FLOOR_TABLE)
  string(REPLACE " " ";" row "${row}")
  list(POP_FRONT row level name)
  list(APPEND SINEW_FLOORS ${name})
  set(closure ${name})
  foreach(dep IN LISTS row)
    if(NOT DEFINED closure_${dep})
      message(FATAL_ERROR "engine floor '${name}' depends on '${dep}', which is not listed before it")
    endif()
    list(APPEND closure ${closure_${dep}})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set(closure_${name} ${closure})
  string(APPEND table_file "set(SINEW_FLOOR_LEVEL_${name} ${level})\nset(SINEW_FLOOR_DEPS_${name} \"${row}\")\n"
                           "set(SINEW_FLOOR_CLOSURE_${name} \"${closure}\")\n")
endforeach()
# Read by the layering tests (tests/layering).
file(WRITE ${floors_dir}/floors.cmake "set(SINEW_FLOORS \"${SINEW_FLOORS}\")\n${table_file}")
set(SINEW_FLOORS_FILE ${floors_dir}/floors.cmake CACHE INTERNAL "the engine's floor table")
set(SINEW_FLOORS_INCLUDE_DIR ${floors_dir} CACHE INTERNAL "the engine floors' include folders")

add_library(sinew_engine SHARED)
target_include_directories(sinew_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_engine PUBLIC SimTKsimbody SimTKmath SimTKcommon Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(sinew_engine PRIVATE thread_pool::thread_pool)

foreach(name IN LISTS SINEW_FLOORS)
  # The floor's include folder: a link per visible folder (stale ones removed).
  foreach(other IN LISTS SINEW_FLOORS)
    set(link ${floors_dir}/${name}/${other})
    if(other IN_LIST closure_${name})
      if(NOT IS_SYMLINK ${link})
        file(MAKE_DIRECTORY ${floors_dir}/${name})
        file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${other} ${link} SYMBOLIC)
      endif()
    elseif(IS_SYMLINK ${link})
      file(REMOVE ${link})
    endif()
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(sinew_${name} OBJECT ${sources})
  target_include_directories(sinew_${name} PRIVATE ${floors_dir}/${name})
  target_sources(sinew_engine PRIVATE $<TARGET_OBJECTS:sinew_${name}>)
  # Simbody from the floor `model` up, and only through model/simbody.h.
  if("model" IN_LIST closure_${name})
    target_link_libraries(sinew_${name} PRIVATE SimTKsimbody SimTKmath SimTKcommon)
  endif()
endforeach()

target_compile_definitions(sinew_util PRIVATE SINEW_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_compile_definitions(sinew_plugin PRIVATE SINEW_VERSION="${PROJECT_VERSION}")
target_link_libraries(sinew_analysis PRIVATE thread_pool::thread_pool)

if(SINEW_USE_PCH)
  # Simbody.h costs ~5 s per file; the wrapper keeps NDEBUG out of it. One
  # precompiled header, built for the floor `model` and reused by the floors
  # above it whose sources include Simbody.
  target_precompile_headers(sinew_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/model/simbody.h)
  foreach(name path muscle assembly simulation)
    target_precompile_headers(sinew_${name} REUSE_FROM sinew_model)
  endforeach()
endif()
