# crane::kinematics: the equations (eq. 1-29, the cylinder linkages) as
# functions of a geometry value, plain C++ and Eigen. No numbers of a crane:
# the plant and the controller each bring their own.
add_library(crane_kinematics STATIC linkage.cc kinematics.cc linkage_table.cc)
add_library(crane::kinematics ALIAS crane_kinematics)
target_include_directories(crane_kinematics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_kinematics PUBLIC Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
