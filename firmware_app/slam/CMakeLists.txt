# SLAM components of the onboard executable (issue 6).
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)

# ORB features: pyramid, FAST per cell with a threshold fallback, quadtree spreading, rBRIEF.
add_library(explorb_slam_features STATIC features/OrbExtractor.cpp features/Quadtree.cpp features/Rbrief.cpp)
# Its State keeps a type of the file's anonymous namespace: GCC refuses that in a unity file
# (-Wsubobject-linkage, as in a header), so it is compiled on its own in unity builds.
set_source_files_properties(features/OrbExtractor.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(explorb_slam_features PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_features PUBLIC opencv_core opencv_imgproc opencv_features2d PRIVATE explorb_warnings)

# Geometry and optimisation: SE(3), the RGB-D camera, reprojection residuals with analytic
# Jacobians, motion-only bundle adjustment.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(explorb_slam_optim STATIC optim/PoseOptimizer.cpp optim/OdometryPrior.cpp geometry/RigidAlignment.cpp)
target_include_directories(explorb_slam_optim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_optim PUBLIC Eigen3::Eigen PRIVATE explorb_warnings)

# Frames, the map and tracking (issue 6, part 1 in progress).
find_package(OpenCV REQUIRED COMPONENTS imgcodecs)
add_library(explorb_slam_tracking STATIC frame/Frame.cpp map/Map.cpp map/MapSnapshot.cpp tracking/Tracker.cpp mapping/LocalMapping.cpp mapping/Triangulation.cpp mapping/Culling.cpp
            map/MapCorrection.cpp tracking/Relocalisation.cpp loop/WordMatching.cpp loop/LoopDetector.cpp loop/LoopClosing.cpp loop/GlobalBa.cpp)
target_include_directories(explorb_slam_tracking PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_slam_tracking PUBLIC explorb_slam_features explorb_slam_optim explorb_slam_ba explorb_slam_place PRIVATE explorb_warnings)

add_executable(explorb-slam-offline tools/SlamOffline.cpp)
target_link_libraries(explorb-slam-offline PRIVATE explorb_slam_tracking explorb_formats explorb_config opencv_imgcodecs explorb_warnings)

# Local bundle adjustment: LM on the Schur-reduced camera system, CHOLMOD (SuiteSparse) for the
# reduced system; the CHOLMOD wrapper (solves, log-determinants) is shared with the pose graph.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(explorb_slam_ba STATIC optim/BundleAdjuster.cpp optim/BaSystem.cpp optim/Cholmod.cpp optim/PoseGraphOptimizer.cpp)
target_include_directories(explorb_slam_ba PUBLIC ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(explorb_slam_ba PUBLIC explorb_slam_optim ${CHOLMOD_LIBRARY} PRIVATE explorb_warnings)
add_subdirectory(place)
