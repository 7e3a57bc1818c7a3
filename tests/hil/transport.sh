# Runs inside the vcan VM: the project's SocketCAN transport on vcan0, link up, down, up again.
set -eu
echo "== link up";   ./hil_can_transport up
ip link set down vcan0
echo "== link down"; ./hil_can_transport down
ip link set up vcan0
echo "== up again";  ./hil_can_transport again
