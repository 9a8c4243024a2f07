# The NLDI controller and the autopilot outer loops: a plain library (Eigen
# only), no DDS, MPI or clock.
add_library(pilcfd_control STATIC rigid_body.cpp linear_model.cpp nldi.cpp outer_loops.cpp)
add_library(pilcfd::control ALIAS pilcfd_control)
target_include_directories(pilcfd_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pilcfd_control PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json pilcfd_warnings)
