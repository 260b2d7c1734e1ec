sinew_add_plugin(csv register.cpp csv_writer.cpp)
