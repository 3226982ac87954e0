# crane::renders: OSMesa off-screen rendering of the comparison videos
# (ffmpeg encodes them), gnuplot plots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(crane_renders STATIC gl_context.cc frame_recorder.cc ffmpeg_encoder.cc comparison_renderer.cc palette.cc
            ticks.cc gnuplot.cc plots.cc batch_plots.cc render_experiment.cc)
add_library(crane::renders ALIAS crane_renders)
target_include_directories(crane_renders PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_renders PUBLIC crane::studies crane::sim mujoco::mujoco PRIVATE PkgConfig::OSMESA fmt::fmt crane_warnings)
