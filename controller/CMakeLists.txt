# crane::interface: the crane interface and its lifecycle (what every backend implements).
add_library(crane_interface STATIC io/crane_io.cc)
add_library(crane::interface ALIAS crane_interface)
target_include_directories(crane_interface PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_interface PUBLIC crane::core fmt::fmt PRIVATE $<BUILD_INTERFACE:crane_warnings>)

# crane::controller: the deflection compensator of Figure 3 (no MuJoCo, no
# allocation in the cyclic step) on its nominal crane, its estimator and training.
add_library(crane_controller STATIC
  kinematics/nominal.cc
  path/trajectory.cc
  path/oil_compression.cc
  filter/bandpass.cc
  filter/frequency_identifier.cc
  estimator/estimator.cc
  estimator/training.cc
  estimator/campaign_file.cc
  compensator/static_compensator.cc
  compensator/stiffness_adaptation.cc
  controller_config.cc
  deflection_controller.cc)
add_library(crane::controller ALIAS crane_controller)
target_include_directories(crane_controller PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_controller PUBLIC crane::interface crane::kinematics Eigen3::Eigen fmt::fmt
                      PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:crane_warnings>)
