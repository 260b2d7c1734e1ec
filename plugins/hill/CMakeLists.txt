# Static equilibrium of a Hill-type musculotendon with constant-width pennation,
# shared by the muscle-model plugins that give their curves as functions
# (thelen2003). Linked into each plugin; not a plugin itself.
add_library(sinew_hill STATIC fixed_width_equilibrium.cpp)
target_link_libraries(sinew_hill PUBLIC sinew_engine)
target_include_directories(sinew_hill PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(sinew_hill PROPERTIES CXX_VISIBILITY_PRESET hidden)
