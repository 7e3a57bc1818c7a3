#!/usr/bin/env bash
# Every C++ file of the project is formatted as .clang-format says (clang-format --dry-run --Werror);
# names each file that is not, with how to fix it, and exits 1. Files come from git when ROOT is a
# checkout, else from find.
#   tests/structure/format.sh [ROOT]
#   tests/structure/format.sh --self-test   an unformatted file fails the check, a formatted one passes
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
command -v clang-format >/dev/null || { echo "format: clang-format is not installed (toolchain/install-deps.sh)" >&2; exit 2; }

if [ "${1:-}" = "--self-test" ]; then
  scratch="$(mktemp -d)"
  trap 'rm -rf "$scratch"' EXIT
  cp "$here/../../.clang-format" "$scratch/"
  mkdir -p "$scratch/tests"
  printf 'int  f( int x ){return x;}\n' > "$scratch/tests/bad.cpp"
  if "$0" "$scratch" >/dev/null; then echo "self-test: an unformatted file passed"; exit 1; fi
  clang-format -i "$scratch/tests/bad.cpp"
  "$0" "$scratch" >/dev/null || { echo "self-test: a formatted file failed"; exit 1; }
  echo "self-test: an unformatted file fails the check, the same file formatted passes"
  exit 0
fi

root="${1:-$here/../..}"
cd "$root"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1 && [ "$(git rev-parse --show-toplevel)" = "$(pwd -P)" ]; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
else
  mapfile -t files < <(find . -path ./build\* -prune -o \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print)
fi
[ ${#files[@]} -gt 0 ] || { echo "format: no C++ files under $root"; exit 1; }
# One clang-format for all files; its warnings name the files that differ.
if report="$(clang-format --dry-run --Werror "${files[@]}" 2>&1)"; then
  echo "format: ${#files[@]} files formatted as .clang-format says"
  exit 0
fi
mapfile -t bad < <(printf '%s\n' "$report" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)
printf 'format: not formatted: %s\n' "${bad[@]}"
echo "format: ${#bad[@]} of ${#files[@]} files; run: clang-format -i ${bad[*]}"
exit 1
