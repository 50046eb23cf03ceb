add_library(pointing_common STATIC check.cpp atomic_file.cpp stats.cpp cli.cpp yaml_reader.cpp
  yaml_fields.cpp)
add_library(pointing::common ALIAS pointing_common)
target_include_directories(pointing_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(pointing_common PUBLIC cxx_std_20)
# cli.cpp tells a usage error (Boost.Program_options) from others.
# yaml_reader.h hands out YAML::Node; yaml_fields.h tables Eigen::Vector3d members.
target_link_libraries(pointing_common PUBLIC yaml-cpp Eigen3::Eigen PRIVATE Boost::program_options)
