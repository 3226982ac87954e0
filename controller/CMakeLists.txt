# crane::kinematics: plain C++ and Eigen, no MuJoCo (docs/model.md).
add_library(crane_kinematics STATIC
  kinematics/linkage.cc
  kinematics/kinematics.cc
  kinematics/linkage_table.cc)
add_library(crane::kinematics ALIAS crane_kinematics)
target_include_directories(crane_kinematics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_kinematics PUBLIC Eigen3::Eigen PRIVATE fmt::fmt crane_warnings)
