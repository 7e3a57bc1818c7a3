# rt/explorb/command, ground -> robot.
uint8 START=1
uint8 PAUSE=2
uint8 RESUME=3
uint8 STOP=4
uint8 RETURN=5
std_msgs/Header header
uint8 command
uint32 sequence_number
