# Millard et al. 2012 equilibrium musculotendon (OpenSim's Millard2012EquilibriumMuscle
# curves, quintic Bezier splines), registered as "millard2012".
sinew_add_plugin(millard2012 register.cpp millard2012_muscle.cpp millard2012_dynamics.cpp quintic_bezier_curve.cpp)
target_link_libraries(sinew_plugin_millard2012 PRIVATE sinew_hill)
