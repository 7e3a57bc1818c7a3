# The simulator's world: the AWS RoboMaker SDF worlds (tinyxml2 + Assimp + OpenCV for textures)
# and the built-in procedural world, as triangle meshes ready for ray casting (World.hpp).
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(explorb_sim_world STATIC
  World.cpp WorldLoader.cpp SdfXml.cpp MeshImport.cpp PathResolve.cpp Textures.cpp ProceduralWorld.cpp
  FreeSpace.cpp)
target_include_directories(explorb_sim_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb_sim_world
  PUBLIC opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs assimp::assimp tinyxml2::tinyxml2 explorb_warnings)
