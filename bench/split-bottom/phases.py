#!/usr/bin/python3
"""Where the time of `granulo solve prm/split-bottom.prm` goes, on 1 core and
on 2 MPI ranks: the per-phase timing that granulo writes into summary.json
("timing": wall and CPU seconds and calls per phase and process), side by
side for the runs, with the process wall time measured around each run and
the 1-minute load average before it.

    bench/split-bottom/phases.py build/bin/granulo            # serial, 2 ranks, serial, 2 ranks
    bench/split-bottom/phases.py build/bin/granulo --repeat 3 # three of each
    bench/split-bottom/phases.py build/bin/granulo -- --set Mesh\\ refinement/Refinement\\ cycles=0

Runs are alternated (serial, 2 ranks, serial, ...) so that a change of load
hits both. A cell reads "wall" (process 0) for the serial run and
"wall (cpu rank 0 / cpu rank 1)" for 2 ranks. Phases nest by '/': a phase
includes those named below it. "outside solve" is the process wall time
minus the solve phase; "exit" is the process wall time minus the process
age when summary.json was written (MPI_Finalize, destructors). The output
folders go to a temporary directory.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
prm = os.path.join(repo, "prm", "split-bottom.prm")


def load():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def run(granulo, ranks, directory, extra):
    command = [granulo, "solve", prm, "--set", "Output/Directory=" + directory] + extra
    if ranks > 1:
        command = ["mpirun", "--allow-run-as-root", "-np", str(ranks)] + command
    before = load()
    start = time.monotonic()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    return {"ranks": ranks, "load": before, "process": wall, "summary": summary}


def main():
    args = sys.argv[1:]
    extra = []
    if "--" in args:
        extra = args[args.index("--") + 1:]
        args = args[:args.index("--")]
    repeat = 2
    if "--repeat" in args:
        repeat = int(args[args.index("--repeat") + 1])
        del args[args.index("--repeat"):args.index("--repeat") + 2]
    if len(args) != 1:
        sys.exit(__doc__)
    granulo = os.path.abspath(args[0])
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeat):
            for ranks in (1, 2):
                runs.append(run(granulo, ranks, os.path.join(tmp, "%d-%d" % (k, ranks)), extra))
    names = []
    for r in runs:
        for name in r["summary"]["timing"]["phases"]:
            if name not in names:
                names.append(name)
    names.sort()
    header = ["phase (calls)"] + ["%s, load %.2f" % ("1 core" if r["ranks"] == 1 else "2 ranks", r["load"]) for r in runs]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))

    def cell(r, wall, cpus):
        if r["ranks"] == 1:
            return "%.2f" % wall
        return "%.2f (%s)" % (wall, " / ".join("%.2f" % c for c in cpus))

    rows = [("process wall [s]", [("%.2f" % r["process"]) for r in runs]),
            ("outside solve", [("%.2f" % (r["process"] - r["summary"]["wall_time_s"])) for r in runs]),
            ("exit", [("%.2f" % (r["process"] - r["summary"]["timing"]["process_age_s"])) for r in runs]),
            ("Newton iterations", [str(r["summary"]["newton_iterations"]) for r in runs])]
    for name in names:
        cells = []
        calls = ""
        for r in runs:
            p = r["summary"]["timing"]["phases"].get(name)
            if p is None:
                cells.append("")
                continue
            calls = " (%d)" % p["calls"] if p["calls"] else ""
            cells.append(cell(r, p["wall_s"][0], p["cpu_s"]))
        rows.append((name + calls, cells))
    for name, cells in rows:
        print("| " + " | ".join([name] + cells) + " |")
    torques = [r["summary"]["torques"] for r in runs]
    worst = max(abs(t[w] - torques[0][w]) / abs(torques[0][w]) for t in torques for w in t)
    print("\nlargest relative torque difference between the runs: %.1e" % worst)


if __name__ == "__main__":
    main()
