# Zajac 1989 Hill-type musculotendon model, registered as the muscle model "zajac".
sinew_add_plugin(zajac
  register.cpp
  zajac_dynamics.cpp
  zajac_muscle.cpp)
