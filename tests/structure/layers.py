#!/usr/bin/env python3
"""The project's layers, checked from the sources: every `#include "..."` of a source file is an arrow
from the file's folder to the included file's folder, and these arrows must not exist (issue 21):

  sim_bridge/                 -> firmware_app/       (the simulator and the ground side talk to the
                                                      robot over DDS and CAN only)
  firmware_app/{slam, graph, decision, mapping, navigation, mission}
                              -> drivers/dds, drivers/can   (algorithms are plain libraries)
  firmware_app/tasks/         -> drivers/dds   (the robot's DDS writers are telemetry/'s, its readers
                                                drivers/sensors'; tasks are glue between them)
  realtime/                   -> anything else of the project
  drivers/                    -> firmware_app/, sim_bridge/
  drivers/formats/            -> any other part of the project (the floor stands on nothing)

Usage: layers.py [ROOT]   checks the tree at ROOT (default: this file's project), prints each
                          forbidden arrow as FILE:LINE: FROM -> TO, and exits 1 if there is one.
       layers.py --self-test   checks that a tree with each forbidden arrow fails and a clean one passes.
"""
import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = ('.cpp', '.hpp', '.h', '.c', '.cc', '.in')
TOP = ('drivers', 'firmware_app', 'realtime', 'sim_bridge', 'tests', 'toolchain')
ALGORITHMS = ('slam', 'graph', 'decision', 'mapping', 'navigation', 'mission')

# (name, does `src` (a path from the root) live in the rule's layer, is `dst` forbidden for it)
RULES = [
    ('sim_bridge -> firmware_app',
     lambda s: s.startswith('sim_bridge/'), lambda d: d.startswith('firmware_app/')),
    ('firmware_app algorithms -> drivers/dds|can',
     lambda s: s.split('/')[:2] in (['firmware_app', a] for a in ALGORITHMS),
     lambda d: d.startswith(('drivers/dds/', 'drivers/can/'))),
    ('firmware_app/tasks -> drivers/dds',
     lambda s: s.startswith('firmware_app/tasks/'), lambda d: d.startswith('drivers/dds/')),
    ('realtime -> the rest of the project',
     lambda s: s.startswith('realtime/'), lambda d: d.split('/')[0] in TOP and not d.startswith('realtime/')),
    ('drivers -> firmware_app|sim_bridge',
     lambda s: s.startswith('drivers/'), lambda d: d.startswith(('firmware_app/', 'sim_bridge/'))),
    ('drivers/formats -> the rest of the project',
     lambda s: s.startswith('drivers/formats/'),
     lambda d: d.split('/')[0] in TOP and not d.startswith('drivers/formats/')),
]


def arrows(root):
    """Yields (file, line number, included path) for every quoted include under root's layers."""
    for top in TOP:
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                if not name.endswith(SOURCES):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root).replace(os.sep, '/')
                with open(path, encoding='utf-8', errors='replace') as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m:
                            yield rel, number, m.group(1)


def violations(root):
    out = []
    for src, number, dst in arrows(root):
        for name, inLayer, forbidden in RULES:
            if inLayer(src) and forbidden(dst):
                out.append(f'{src}:{number}: {name}: includes "{dst}"')
    return out


def self_test():
    bad = {
        'sim_bridge/simulator/world/A.cpp': 'firmware_app/slam/map/Map.hpp',
        'firmware_app/navigation/B.cpp': 'drivers/can/CanFrame.hpp',
        'firmware_app/decision/C.hpp': 'drivers/dds/Endpoint.hpp',
        'firmware_app/tasks/K.cpp': 'drivers/dds/Endpoint.hpp',
        'realtime/sched/D.cpp': 'drivers/formats/Tum.hpp',
        'drivers/sensors/E.cpp': 'firmware_app/mapping/Types.hpp',
        'drivers/formats/F.cpp': 'realtime/time/Time.hpp',
    }
    fine = {
        'firmware_app/tasks/G.cpp': 'drivers/can/CanFrame.hpp',
        'firmware_app/telemetry/L.cpp': 'drivers/dds/Endpoint.hpp',
        'sim_bridge/ground/report/H.cpp': 'drivers/formats/Tum.hpp',
        'firmware_app/slam/I.cpp': 'drivers/formats/Tum.hpp',
        'tests/unit/J.cpp': 'firmware_app/slam/map/Map.hpp',
    }
    failures = 0
    for case, expect in ((bad, len(bad)), (fine, 0)):
        with tempfile.TemporaryDirectory() as root:
            for src, dst in case.items():
                os.makedirs(os.path.dirname(os.path.join(root, src)), exist_ok=True)
                with open(os.path.join(root, src), 'w') as f:
                    f.write(f'#include <vector>\n#include "{dst}"\n')
            found = violations(root)
            if len(found) != expect:
                failures += 1
                print(f'self-test: expected {expect} forbidden arrows, found {len(found)}: {found}')
    print('self-test: ' + ('failed' if failures else 'each forbidden arrow is caught, the allowed ones pass'))
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ['--self-test']:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')
    found = violations(root)
    for v in found:
        print(v)
    count = sum(1 for _ in arrows(root))
    print(f'layers: {count} includes checked, {len(found)} forbidden')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
