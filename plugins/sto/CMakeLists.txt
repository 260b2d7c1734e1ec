# OpenSim storage files (.sto), one per quantity as OpenSim's MuscleAnalysis writes them.
sinew_add_plugin(sto register.cpp sto_writer.cpp)
