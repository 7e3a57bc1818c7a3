# SLAM components of the onboard executable (issue 6).
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)

# ORB features: pyramid, FAST per cell with a threshold fallback, quadtree spreading, rBRIEF.
add_library(explorb_slam_features STATIC features/OrbExtractor.cpp features/Quadtree.cpp features/Rbrief.cpp)
target_include_directories(explorb_slam_features PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_features PUBLIC opencv_core opencv_imgproc opencv_features2d PRIVATE explorb_warnings)

# Geometry and optimisation: SE(3), the RGB-D camera, reprojection residuals with analytic
# Jacobians, motion-only bundle adjustment.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(explorb_slam_optim STATIC optim/PoseOptimizer.cpp)
target_include_directories(explorb_slam_optim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_optim PUBLIC Eigen3::Eigen PRIVATE explorb_warnings)

# The TUM RGB-D formats and the absolute trajectory error; explorb-slam-offline.
add_library(explorb_slam_eval STATIC io/Tum.cpp eval/Ate.cpp)
target_include_directories(explorb_slam_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_eval PUBLIC Eigen3::Eigen PRIVATE explorb_warnings)
add_executable(explorb-slam-offline tools/SlamOffline.cpp)
target_link_libraries(explorb-slam-offline PRIVATE explorb_slam_eval explorb_warnings)
