#!/usr/bin/env python3
"""Prints N free UDP ports on 127.0.0.1, space-separated: each test's own, chosen when it runs, so
that tests running at the same time (or a leftover process) never share a port.

  free_udp_ports.py N
"""
import socket
import sys

if len(sys.argv) != 2 or not sys.argv[1].isdigit() or not 1 <= int(sys.argv[1]) <= 16:
    sys.exit("usage: free_udp_ports.py N (1..16)")
# All held open until every one is chosen, so the N are distinct; the kernel hands out ports from
# its ephemeral range, which it does not reuse at once.
socks = []
for _ in range(int(sys.argv[1])):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    socks.append(s)
print(" ".join(str(s.getsockname()[1]) for s in socks))
for s in socks:
    s.close()
