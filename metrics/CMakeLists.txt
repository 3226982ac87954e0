# crane::metrics: what a run is judged by (verdicts, the damping fit), for the
# simulated runs and `crane deploy` alike. No MuJoCo.
add_library(crane_metrics STATIC verdict.cc damping.cc deflection.cc)
add_library(crane::metrics ALIAS crane_metrics)
target_include_directories(crane_metrics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_metrics PUBLIC Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
