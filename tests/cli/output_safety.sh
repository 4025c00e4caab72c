#!/bin/bash
# Output/Directory never costs the user a file (issue 11, part 1): every
# case that once deleted a user's file is refused before any work, with a
# one-line message and a non-zero exit, and the user's files are intact
# afterwards. A folder granulo made itself is replaced, and only its own
# files go.
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2> /dev/null; rm -rf "$work"' EXIT
cd "$work"
failures=0
passed=0
base="$src/prm/couette-1d-nonlocal.prm"
dem_prm="$src/prm/dem-simple-shear.prm"
quick_dem=(--set "Particles/Number of particles=200" --set "Integration/Number of steps=200"
           --set "Integration/Preparation strain=0"
           --set "Simple shear/Box length x=8" --set "Simple shear/Box length z=8"
           --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0"
           --set "Output/Sample interval=50")

fail() { echo "FAIL $1"; failures=$((failures + 1)); }
pass() { echo "ok   $1"; passed=$((passed + 1)); }

# refused NAME TEXT ARGS...: non-zero exit, one line on stderr holding TEXT,
# and no staging folder left behind.
refused() {
  local name=$1 text=$2
  shift 2
  "$granulo" "$@" > stdout.txt 2> stderr.txt
  local rc=$?
  local lines
  lines=$(grep -c . stderr.txt)
  if [ $rc -eq 0 ] || [ "$lines" -ne 1 ] || ! grep -q -- "$text" stderr.txt ||
     find . -name '.*partial*' | grep -q .; then
    fail "$name: rc=$rc lines=$lines: $(cat stderr.txt)"
    return 1
  fi
  echo "     $name: $(cat stderr.txt)"
  return 0
}

# 1. An existing file of the user's.
echo "my results" > results.txt
if refused "existing file" "is not a folder" solve "$base" --set Output/Directory=results.txt &&
   [ -f results.txt ] && [ "$(cat results.txt)" = "my results" ]; then
  pass "existing file kept"
else fail "existing file kept"; fi

# 2. A folder holding the user's notes.
mkdir keep && echo "notes" > keep/notes.txt
if refused "foreign folder" "notes.txt" solve "$base" --set Output/Directory=keep &&
   [ "$(cat keep/notes.txt)" = "notes" ] && [ "$(ls -A keep)" = "notes.txt" ]; then
  pass "folder with notes.txt kept"
else fail "folder with notes.txt kept"; fi

# 3. A folder holding a sub-folder of the user's.
mkdir -p runs/old && echo "data" > runs/old/data.csv
if refused "foreign sub-folder" "old" solve "$base" --set Output/Directory=runs &&
   [ "$(cat runs/old/data.csv)" = "data" ]; then
  pass "sub-folder kept"
else fail "sub-folder kept"; fi

# 4. The current folder, holding the parameter file and another file.
mkdir here && cp "$base" here/case.prm && echo "x" > here/other.txt
if (cd here && refused "current folder" "current folder" solve case.prm --set Output/Directory=.) &&
   [ -f here/case.prm ] && [ -f here/other.txt ]; then
  pass "current folder refused, its files kept"
else fail "current folder refused, its files kept"; fi
if (cd here && refused "current folder, trailing slash" "current folder" solve case.prm \
      --set "Output/Directory=$PWD/") && [ -f here/case.prm ]; then
  pass "current folder by absolute path refused"
else fail "current folder by absolute path refused"; fi

# 5. A parent of the current folder, and the home folder.
if (cd here && refused "parent folder" "parent of the current folder" solve case.prm \
      --set Output/Directory=..) && [ -f here/other.txt ]; then
  pass "parent folder refused"
else fail "parent folder refused"; fi
mkdir home && echo "y" > home/.profile
if HOME="$work/home" refused "home folder" "home folder" solve "$base" \
      --set "Output/Directory=$work/home" && [ -f home/.profile ]; then
  pass "home folder refused"
else fail "home folder refused"; fi

# 6. A symbolic link to a folder of the user's.
mkdir linked && echo "z" > linked/z.txt && ln -s linked link
if refused "symbolic link" "symbolic link" solve "$base" --set Output/Directory=link &&
   [ -f linked/z.txt ] && [ -L link ]; then
  pass "symbolic link refused"
else fail "symbolic link refused"; fi

# 7. granulo's own folder is replaced, and only its own files go; an empty
#    folder may be used.
"$granulo" solve "$base" --set Output/Directory=own > /dev/null 2>&1
first=$(stat -c %Y own/summary.json 2> /dev/null)
sleep 1
if "$granulo" solve "$base" --set Output/Directory=own > /dev/null 2> stderr.txt &&
   [ -f own/summary.json ] && [ -f own/.granulo-output ] &&
   [ "$(stat -c %Y own/summary.json)" != "$first" ] &&
   ! ls -A | grep -q -e partial -e '\.old-'; then
  pass "own folder replaced"
else fail "own folder replaced: $(cat stderr.txt)"; fi
mkdir empty
if "$granulo" solve "$base" --set Output/Directory=empty > /dev/null 2>&1 && [ -f empty/profile.csv ]; then
  pass "empty folder used"
else fail "empty folder used"; fi

# 8. A user's file added to granulo's folder makes it the user's.
echo "mine" > own/analysis.txt
if refused "own folder with a user's file" "analysis.txt" solve "$base" --set Output/Directory=own &&
   [ "$(cat own/analysis.txt)" = "mine" ] && [ -f own/summary.json ]; then
  pass "user's file in own folder kept"
else fail "user's file in own folder kept"; fi

# 9. A failed solve leaves the previous results whole.
"$granulo" solve "$base" --set Output/Directory=prev > /dev/null 2>&1
before=$(md5sum prev/profile.csv)
"$granulo" solve "$base" --set Output/Directory=prev --set "Nonlinear solver/Maximum iterations=1" \
  > /dev/null 2>&1
if [ $? -ne 0 ] && [ "$(md5sum prev/profile.csv)" = "$before" ] && ! ls -A | grep -q partial; then
  pass "failed solve keeps previous results"
else fail "failed solve keeps previous results"; fi

# 10. A staging folder of a killed run is cleared by the next run; a hidden
#     folder of the user's with a similar name is not.
mkdir .stale.partial-999999 && printf 'granulo staging folder\n' > .stale.partial-999999/.granulo-output
mkdir .stale.partial-888888 && echo "user" > .stale.partial-888888/keep.txt
if "$granulo" solve "$base" --set Output/Directory=stale > /dev/null 2>&1 &&
   [ ! -e .stale.partial-999999 ] && [ -f .stale.partial-888888/keep.txt ] && [ -f stale/summary.json ]; then
  pass "abandoned staging folder cleared, user's hidden folder kept"
else fail "abandoned staging folder cleared, user's hidden folder kept"; fi
rm -rf .stale.partial-888888

# 11. The same protection for granulo dem, and for its checkpoint file.
mkdir dem-keep && echo "notes" > dem-keep/notes.txt
if refused "dem: foreign folder" "notes.txt" dem "$dem_prm" "${quick_dem[@]}" \
      --set Output/Directory=dem-keep && [ "$(ls -A dem-keep)" = "notes.txt" ]; then
  pass "dem: folder with notes.txt kept"
else fail "dem: folder with notes.txt kept"; fi
echo "precious" > my.checkpoint
if refused "dem: foreign checkpoint file" "not a granulo DEM checkpoint" dem "$dem_prm" "${quick_dem[@]}" \
      --set Output/Directory=dem-new --set Checkpoint/Interval=100 --set Checkpoint/File=my.checkpoint &&
   [ "$(cat my.checkpoint)" = "precious" ] && [ ! -e dem-new ]; then
  pass "dem: foreign checkpoint file kept"
else fail "dem: foreign checkpoint file kept"; fi
if "$granulo" dem "$dem_prm" "${quick_dem[@]}" --set Output/Directory=dem-own > /dev/null 2>&1 &&
   "$granulo" dem "$dem_prm" "${quick_dem[@]}" --set Output/Directory=dem-own > /dev/null 2>&1 &&
   [ -f dem-own/summary.json ] && [ -d dem-own/snapshots ]; then
  pass "dem: own folder replaced"
else fail "dem: own folder replaced"; fi

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
