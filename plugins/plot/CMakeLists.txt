# Plots of tables (.svg, .png) drawn by gnuplot, run as a child process.
sinew_add_plugin(plot register.cpp gnuplot_plot_writer.cpp)
