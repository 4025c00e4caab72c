#!/bin/bash
# Print the shared libraries a granulo executable loads, most looked-up
# symbol definer first (from the dynamic loader's own binding trace).
#   cmake/startup_library_order.sh build/bin/granulo [N] > cmake/startup_library_order.txt
# Used by CMakeLists.txt to put these libraries first in DT_NEEDED: every
# symbol lookup walks the global scope in load order, and deal.II's ~200
# dependencies make that walk most of the start-up time.
set -eu
binary=$1
n=${2:-80}
trace=$(mktemp -d)
trap 'rm -rf "$trace"' EXIT
LD_DEBUG=bindings LD_DEBUG_OUTPUT="$trace/ld" "$binary" --help > /dev/null 2>&1 || true
cat "$trace"/ld.* | sed -n 's/.* to \([^ ]*\) \[.*/\1/p' | grep -v "$(basename "$binary")\$" |
  sort | uniq -c | sort -rn | head -n "$n" | awk '{print $2}' | xargs -n1 basename
