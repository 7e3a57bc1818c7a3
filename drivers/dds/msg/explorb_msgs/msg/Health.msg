# rt/explorb/health, 1 Hz.
uint32 FAULT_DRIVE=1
uint32 FAULT_SENSOR=2
uint32 FAULT_TRACKING=4
uint32 FAULT_BUDGET=8
std_msgs/Header header
DriveHealth[] drives
SensorHealth[] sensors
uint32 faults
uint64 can_error_frames
