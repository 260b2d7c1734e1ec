# The engine library: spec, math, model (Simbody), paths, analyses, tables, plugins.
file(GLOB SINEW_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(sinew_engine SHARED ${SINEW_ENGINE_SOURCES})
target_include_directories(sinew_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_engine PUBLIC SimTKsimbody SimTKmath SimTKcommon Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(sinew_engine PRIVATE thread_pool::thread_pool)
target_compile_definitions(sinew_engine PRIVATE
  SINEW_VERSION="${PROJECT_VERSION}"
  SINEW_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
if(SINEW_USE_PCH)
  # Simbody.h costs ~5 s per file; the wrapper keeps NDEBUG out of it.
  target_precompile_headers(sinew_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/model/simbody.h)
endif()
