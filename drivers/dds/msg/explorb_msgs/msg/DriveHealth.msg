uint8 DRIVE_UNKNOWN=0
uint8 DRIVE_DISABLED=1
uint8 DRIVE_ENABLED=2
uint8 DRIVE_FAULT=3
uint8 DRIVE_LOST=4
uint8 node_id                     # CANopen node: 1 left, 2 right
uint8 state
bool heartbeat_ok
uint32 emcy_count
uint16 last_emcy_code
