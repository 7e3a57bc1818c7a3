# The simulator: the paper's worlds, the Kinect-class camera and the lidar by ray casting, the
# base's motion and collisions, the emulated CANopen drives, and explorb-sim (app/).
add_subdirectory(world)
add_subdirectory(render)
add_subdirectory(motion)
add_subdirectory(drives)
add_subdirectory(app)
