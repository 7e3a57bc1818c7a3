# rt/explorb/timing, 1 Hz.
std_msgs/Header header
TaskTiming[] tasks
