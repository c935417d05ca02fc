#!/usr/bin/env bash
# Renders the golden-image references with POV-Ray 3.7 (Debian's `povray`).
# Usage: tests/make-references.sh [NAME...]   (default: every case in tests/golden.txt)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
command -v povray >/dev/null || { echo "povray is not installed: apt-get install povray povray-includes" >&2; exit 1; }
mkdir -p "$here/references"
grep -v '^#' "$here/golden.txt" | while read -r name scene _psnr extra; do
  [ -n "$name" ] || continue
  if [ $# -gt 0 ] && ! printf '%s\n' "$@" | grep -qx "$name"; then continue; fi
  aa="-A"; [ -n "$extra" ] && aa="$extra"
  (cd "$here/scenes" && povray +I"$scene" +O"$here/references/$name.png" +W160 +H120 $aa -D -V +WT1 \
     +L/usr/share/povray-3.7/include 2>/dev/null) || { echo "povray failed on $name" >&2; exit 1; }
  echo "$name"
done
