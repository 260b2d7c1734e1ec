# Thelen 2003 Hill-type musculotendon (OpenSim's Thelen2003Muscle), registered as "thelen2003".
sinew_add_plugin(thelen2003 register.cpp thelen2003_muscle.cpp thelen2003_dynamics.cpp)
target_link_libraries(sinew_plugin_thelen2003 PRIVATE sinew_hill)
