#!/bin/bash
# Faults while writing (issue 11, part 4): a run killed with SIGKILL, a
# file-size limit (ulimit -f: the same failed write as a full disk), and a
# truncated or corrupted checkpoint. Each leaves the previous results and
# the previous checkpoint intact, and a later run does not trip over what
# the fault left behind.
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
passed=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
pass() { echo "ok   $1"; passed=$((passed + 1)); }
base="$src/prm/couette-1d-nonlocal.prm"
dem_prm="$src/prm/dem-simple-shear.prm"
dem=(dem "$dem_prm" --set "Particles/Number of particles=200" --set "Simple shear/Box length x=5"
     --set "Simple shear/Box length z=5" --set "Integration/Threads=1"
     --set "Output/Snapshot interval=0" --set "Output/Sample interval=50" --set "Output/Progress interval=0")
# A solve that takes several seconds: many cells, no shooting start.
slow_solve=(--set "Discretization/Number of cells=4000" --set "Nonlinear solver/Stress level shooting=false")

one_line_error() { # stderr file: exactly one line, starting "granulo: error:"
  [ "$(grep -c . "$1")" -eq 1 ] && grep -q "^granulo: error: " "$1"
}
no_staging() { ! find . -maxdepth 1 -name '.*partial*' | grep -q .; }

# kill -9 once the run's staging folder exists (it is made before any work)
# and, with KILL_AFTER=file, once that file exists too: on a loaded machine
# 0.3 s may not reach the first checkpoint.
kill_when_staging() { # name-of-output-folder command...
  local name=$1
  shift
  "$granulo" "$@" > /dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 200); do
    ls -d ".$name.partial-$pid" > /dev/null 2>&1 && break
    sleep 0.05
  done
  if [ -n "${KILL_AFTER:-}" ]; then
    for _ in $(seq 1200); do
      [ -f "$KILL_AFTER" ] && break
      sleep 0.05
    done
  fi
  sleep 0.3
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  [ -d ".$name.partial-$pid" ] # killed mid-way, its staging folder left
}

# 1. kill -9 during granulo solve.
"$granulo" solve "$base" --set Output/Directory=res > /dev/null 2>&1
before=$(md5sum res/profile.csv res/summary.json)
if kill_when_staging res solve "$base" --set Output/Directory=res "${slow_solve[@]}" &&
   [ "$(md5sum res/profile.csv res/summary.json)" = "$before" ]; then
  pass "solve killed mid-way: previous results intact"
else fail "solve killed mid-way: previous results intact"; fi
if "$granulo" solve "$base" --set Output/Directory=res > /dev/null 2> stderr.txt && no_staging &&
   [ -f res/summary.json ]; then
  pass "solve after the kill: runs, and clears the killed run's staging folder"
else fail "solve after the kill: $(cat stderr.txt)"; fi

# 2. kill -9 during granulo dem, with checkpoints: the previous results and
#    the last complete checkpoint stay; restarting from it works.
"$granulo" "${dem[@]}" --set "Integration/Number of steps=200" --set Output/Directory=dres \
  > /dev/null 2>&1
before=$(md5sum dres/summary.json dres/profile.csv)
# The short run's own checkpoint (if any) has other sampling and cannot be
# restarted by the long run: only the killed run's checkpoint is tested.
rm -f dres.checkpoint
if KILL_AFTER=dres.checkpoint kill_when_staging dres "${dem[@]}" --set "Integration/Number of steps=2000000" \
     --set "Checkpoint/Interval=200" --set Output/Directory=dres &&
   [ "$(md5sum dres/summary.json dres/profile.csv)" = "$before" ] && [ -f dres.checkpoint ]; then
  pass "dem killed mid-way: previous results intact, a checkpoint on disk"
else fail "dem killed mid-way: previous results intact, a checkpoint on disk"; fi
if "$granulo" "${dem[@]}" --set "Integration/Number of steps=2000000" --set "Checkpoint/Restart=true" \
     --set "Checkpoint/Stop after step=0" --set Output/Directory=dres > stdout.txt 2> stderr.txt &&
   grep -q "stopped at step" stdout.txt && no_staging; then
  pass "dem restarts from the checkpoint of the killed run"
else fail "dem restarts from the checkpoint of the killed run: $(cat stderr.txt)"; fi

# 3. A file-size limit while writing results: one line, non-zero exit,
#    previous results intact, nothing half-written left.
before=$(md5sum res/profile.csv res/summary.json)
(ulimit -f 64; exec "$granulo" solve "$base" --set Output/Directory=res \
   --set "Discretization/Number of cells=2000") > /dev/null 2> stderr.txt
rc=$?
if [ $rc -ne 0 ] && one_line_error stderr.txt && grep -q "File too large" stderr.txt &&
   [ "$(md5sum res/profile.csv res/summary.json)" = "$before" ] && no_staging; then
  pass "solve at a file-size limit: $(cat stderr.txt)"
else fail "solve at a file-size limit: rc=$rc $(cat stderr.txt)"; fi
before=$(md5sum dres/summary.json dres/profile.csv)
(ulimit -f 12; exec "$granulo" "${dem[@]}" --set "Integration/Number of steps=200" \
   --set "Output/Snapshot interval=100" --set Output/Directory=dres) > /dev/null 2> stderr.txt
rc=$?
if [ $rc -ne 0 ] && one_line_error stderr.txt && grep -q "File too large" stderr.txt &&
   [ "$(md5sum dres/summary.json dres/profile.csv)" = "$before" ] && no_staging; then
  pass "dem at a file-size limit: $(cat stderr.txt)"
else fail "dem at a file-size limit: rc=$rc $(cat stderr.txt)"; fi

# 4. A file-size limit while writing a checkpoint: the previous checkpoint
#    is kept whole and no temporary is left.
"$granulo" "${dem[@]}" --set "Integration/Number of steps=400" --set "Checkpoint/Stop after step=100" \
  --set Output/Directory=ck > /dev/null 2>&1
ck_before=$(md5sum ck.checkpoint)
size_kb=$(( $(stat -c %s ck.checkpoint) / 1024 ))
(ulimit -f $((size_kb / 2)); exec "$granulo" "${dem[@]}" --set "Integration/Number of steps=400" \
   --set "Checkpoint/Stop after step=200" --set Output/Directory=ck) > /dev/null 2> stderr.txt
rc=$?
if [ $rc -ne 0 ] && one_line_error stderr.txt && grep -q "Checkpoint/File" stderr.txt &&
   [ "$(md5sum ck.checkpoint)" = "$ck_before" ] && [ ! -e ck.checkpoint.tmp ] && no_staging; then
  pass "checkpoint at a file-size limit: $(cat stderr.txt)"
else fail "checkpoint at a file-size limit: rc=$rc $(cat stderr.txt)"; fi

# 5. A truncated or corrupted checkpoint is refused on restart.
restart=("${dem[@]}" --set "Integration/Number of steps=400" --set "Checkpoint/Restart=true"
         --set Output/Directory=ck)
head -c $(( $(stat -c %s ck.checkpoint) - 1000 )) ck.checkpoint > cut.checkpoint
cp ck.checkpoint flipped.checkpoint
printf '\x5a' | dd of=flipped.checkpoint bs=1 seek=5000 conv=notrunc status=none
for case in "cut:truncated" "flipped:checksum"; do
  file=${case%%:*}.checkpoint text=${case#*:}
  "$granulo" "${restart[@]}" --set "Checkpoint/File=$file" > /dev/null 2> stderr.txt
  rc=$?
  if [ $rc -ne 0 ] && one_line_error stderr.txt && grep -q "$text" stderr.txt && [ ! -e ck ]; then
    pass "restart from a $text checkpoint refused: $(cat stderr.txt)"
  else fail "restart from a $text checkpoint refused: rc=$rc $(cat stderr.txt)"; fi
done
if "$granulo" "${restart[@]}" > /dev/null 2> stderr.txt && [ -f ck/summary.json ]; then
  pass "restart from the intact checkpoint runs"
else fail "restart from the intact checkpoint runs: $(cat stderr.txt)"; fi

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
