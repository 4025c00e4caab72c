#!/bin/bash
# Commands that run in one process, under `mpirun -np 2`: granulo fit and
# granulo compare (serial 1D forward model; CASES=fit) and granulo dem
# (OpenMP threads in one process; CASES=dem). They refuse: one line from
# process 0 naming the command and mpirun, exit code non-zero, no output
# folder, no staging folder, no checkpoint, nothing on stdout; the same
# files run under `mpirun -np 1` and without mpirun.
# usage: one_process_mpi.sh GRANULO SOURCE_DIR fit|dem
set -u
granulo=$1
src=$2
cases=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
expect_refusal() { # name command prm [--set ...]
  local name=$1 command=$2 prm=$3
  shift 3
  mpirun --allow-run-as-root --oversubscribe -np 2 "$granulo" "$command" "$prm" \
    --set Output/Directory=out "$@" > stdout.txt 2> stderr.txt
  local rc=$?
  local text="granulo: error: granulo $command runs in one process"
  local n
  n=$(grep -c -- "$text" stderr.txt)
  if [ $rc -eq 0 ] || [ "$n" -ne 1 ] || ! grep -q "start it without mpirun (mpirun started 2 processes)" stderr.txt ||
     [ -e out ] || [ -e out.checkpoint ] || ls -a | grep -q partial || [ -s stdout.txt ]; then
    echo "FAIL $name: rc=$rc, $n refusal lines; stderr:"; cat stderr.txt; echo "stdout:"; cat stdout.txt
    failures=$((failures + 1))
  else
    echo "ok   $name: rc=$rc: $(grep -- "$text" stderr.txt)"
  fi
}
case $cases in
  fit)
    expect_refusal "fit, profile (granulo-fem)" fit "$src/prm/fit-couette-xi.prm"
    expect_refusal "fit, local rheology (granulo without deal.II)" fit "$src/prm/fit-mu-of-I.prm"
    expect_refusal "compare" compare "$src/prm/compare-couette.prm"
    # one process under the launcher is a serial run
    if mpirun --allow-run-as-root --oversubscribe -np 1 "$granulo" fit "$src/prm/fit-mu-of-I.prm" \
         --set Output/Directory=one --set Fit/Plot=false > one.log 2>&1 && [ -s one/fit.json ]; then
      echo "ok   mpirun -np 1: the fit runs"
    else
      echo "FAIL mpirun -np 1"; cat one.log; failures=$((failures + 1))
    fi
    # and without mpirun
    if "$granulo" compare "$src/prm/compare-couette.prm" --set Output/Directory=serial > serial.log 2>&1 &&
       [ -s serial/compare.json ]; then
      echo "ok   compare without mpirun"
    else
      echo "FAIL compare without mpirun"; cat serial.log; failures=$((failures + 1))
    fi
    ;;
  dem)
    # a small, short run (checkpoints on, so that a checkpoint written by
    # the refused run would be seen)
    small=(--set "Particles/Number of particles=200" --set "Integration/Number of steps=200"
           --set "Integration/Preparation strain=0" --set "Integration/Threads=1"
           --set "Simple shear/Box length x=8" --set "Simple shear/Box length z=8"
           --set "Output/Progress interval=0" --set "Output/Snapshot interval=0"
           --set "Checkpoint/Interval=100")
    expect_refusal "dem" dem "$src/prm/dem-simple-shear.prm" "${small[@]}"
    expect_refusal "dem, restart" dem "$src/prm/dem-simple-shear.prm" "${small[@]}" \
      --set "Checkpoint/Restart=true"
    if mpirun --allow-run-as-root --oversubscribe -np 1 "$granulo" dem "$src/prm/dem-simple-shear.prm" \
         "${small[@]}" --set Output/Directory=one > one.log 2>&1 && [ -s one/summary.json ] &&
       [ -s one.checkpoint ]; then
      echo "ok   mpirun -np 1: the dem run runs"
    else
      echo "FAIL dem under mpirun -np 1"; cat one.log; failures=$((failures + 1))
    fi
    if "$granulo" dem "$src/prm/dem-simple-shear.prm" "${small[@]}" --set Output/Directory=serial \
         > serial.log 2>&1 && [ -s serial/summary.json ] && cmp -s one/profile.csv serial/profile.csv; then
      echo "ok   dem without mpirun: the same profile.csv as under mpirun -np 1"
    else
      echo "FAIL dem without mpirun"; cat serial.log; failures=$((failures + 1))
    fi
    ;;
  *) echo "usage: $0 GRANULO SOURCE_DIR fit|dem"; exit 2 ;;
esac
exit $failures
