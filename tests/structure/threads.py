#!/usr/bin/env python3
"""ThreadSanitizer runs only the unit tests marked THREADS (label "threads"; tests/unit/CMakeLists.txt
says why). This check keeps that set honest: a unit test whose sources start a thread (std::thread,
std::jthread, std::async, pthread_create, or a scheduler's or deployment's start()) must be marked
THREADS, or TSan would never see it.

  threads.py ROOT         check tests/unit (exit 1 naming each unmarked test and the line)
  threads.py --self-test  plant an unmarked threaded test in a scratch tree and check it is caught
"""
import pathlib
import re
import sys
import tempfile

STARTS = re.compile(r"std::thread\b|std::jthread\b|std::async\b|pthread_create\b|\.start\(\)")
CALL = re.compile(r"explorb_unit_test\((\w+)(.*?)\)\s*$", re.S | re.M)


def unmarked(root: pathlib.Path) -> list:
    found = []
    for cmake in sorted((root / "tests" / "unit").rglob("CMakeLists.txt")):
        for m in CALL.finditer(cmake.read_text()):
            name, body = m.group(1), m.group(2)
            words = body.replace("\n", " ").split()
            if "THREADS" in words or "SOURCES" not in words:
                continue
            sources = []
            for w in words[words.index("SOURCES") + 1:]:
                if w == "LIBS":
                    break
                sources.append(pathlib.Path(w.replace("${PROJECT_SOURCE_DIR}", str(root))))
            for src in sources:
                path = src if src.is_absolute() else cmake.parent / src
                if not path.is_file():
                    continue
                for no, line in enumerate(path.read_text().splitlines(), 1):
                    if STARTS.search(line.split("//")[0]):
                        found.append(f"{name}: {path.relative_to(root)}:{no} starts a thread ({line.strip()}); "
                                     "mark the test THREADS in its CMakeLists.txt")
                        break
    return found


def self_test() -> int:
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        unit = root / "tests" / "unit"
        unit.mkdir(parents=True)
        (unit / "A.cpp").write_text("void f() { std::thread t([] {}); t.join(); }\n")
        (unit / "B.cpp").write_text("// std::thread in a comment only\nint g();\n")
        (unit / "CMakeLists.txt").write_text(
            "explorb_unit_test(unit_a SOURCES A.cpp LIBS x)\n"
            "explorb_unit_test(unit_b SOURCES B.cpp LIBS x)\n"
            "explorb_unit_test(unit_c THREADS SOURCES A.cpp LIBS x)\n")
        found = unmarked(root)
        ok = len(found) == 1 and found[0].startswith("unit_a: tests/unit/A.cpp:1 ")
        print("self-test:", "ok" if ok else f"FAILED, found {found}")
        return 0 if ok else 1


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    found = unmarked(pathlib.Path(sys.argv[1]).resolve())
    for f in found:
        print(f)
    print(f"{len(found)} threaded unit tests not marked THREADS")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
