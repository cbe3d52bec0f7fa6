"""Where a control step's instructions go, library by library (valgrind's callgrind).

Wall-clock times on a shared 2-core machine vary by ±25 % from one run to the next;
instruction counts do not. This script runs the reach case of ``bench_control`` for
``SHORT`` and then ``LONG`` steps under ``valgrind --tool=callgrind`` and prints, per
shared library (ProxSuite, NumPy, the Python interpreter, libc, OpenBLAS, Pinocchio,
DAQP …), the instructions of one control step: the difference of the two runs divided
by ``LONG - SHORT``, so that imports and set-up cancel out. Under valgrind ProxSuite
loads its AVX2 build (valgrind has no AVX-512); the counts are those of that build.

Usage (about two minutes; needs Debian's ``valgrind``)::

    .venv/bin/python bench/profile_step.py [--contacts "8 points"|rectangles]
        [--priority weighted|strict] [--solver proxqp|daqp] [--formulation eliminated|full]

Not part of ``make bench``; ``make profile-step`` runs the default case.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SHORT, LONG = 50, 250  # control steps of the two runs
HERE = Path(__file__).resolve().parent
LIBRARIES = (
    ("proxsuite", "ProxSuite (ProxQP)"),
    ("daqp", "DAQP"),
    ("_multiarray_umath", "NumPy"),
    ("libpython", "Python interpreter"),
    ("libc.so", "libc (memcpy, memset, malloc)"),
    ("openblas", "OpenBLAS"),
    ("pinocchio", "Pinocchio"),
)


def _steps(arguments: argparse.Namespace) -> None:
    """Run ``arguments.steps`` control steps of the reach case (the profiled child)."""
    import numpy as np
    import pinocchio as pin

    sys.path.insert(0, str(HERE))
    import bench_control
    from poise.control.settings import ControllerSettings
    from poise.model import build_mannequin

    mannequin = build_mannequin(1.75, 75.0, "male")
    settings = ControllerSettings(
        formulation=arguments.formulation, priority=arguments.priority, solver=arguments.solver
    )
    controller = bench_control._controller(mannequin, arguments.contacts, settings)
    q, v = mannequin.posture("standing"), np.zeros(mannequin.model.nv)
    for step in range(arguments.steps):
        result = controller.step(q, v, step * bench_control.TIME_STEP)
        v = v + bench_control.TIME_STEP * result.acceleration
        q = pin.integrate(mannequin.model, q, bench_control.TIME_STEP * v)


def _per_library(profile: Path) -> dict[str, int]:
    """Return the instructions of a callgrind profile summed per library."""
    listing = subprocess.run(
        ["callgrind_annotate", "--threshold=100", str(profile)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    totals: dict[str, int] = {}
    for line in listing.splitlines():
        match = re.match(r"\s*([\d,]+) \([^)]*\)\s+.*\[([^\]]+)\]\s*$", line)
        if match is None:
            continue
        library = Path(match.group(2)).name
        label = next((name for key, name in LIBRARIES if key in library), "other")
        totals[label] = totals.get(label, 0) + int(match.group(1).replace(",", ""))
    return totals


def _profile(arguments: argparse.Namespace, steps: int, directory: Path) -> dict[str, int]:
    output = directory / f"callgrind.{steps}"
    command = [
        "valgrind",
        "--tool=callgrind",
        f"--callgrind-out-file={output}",
        sys.executable,
        str(Path(__file__).resolve()),
        "--child",
        str(steps),
        "--contacts",
        arguments.contacts,
        "--priority",
        arguments.priority,
        "--solver",
        arguments.solver,
        "--formulation",
        arguments.formulation,
    ]
    subprocess.run(command, check=True, capture_output=True)
    return _per_library(output)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--contacts", default="8 points", choices=("8 points", "rectangles"))
    parser.add_argument("--priority", default="weighted", choices=("weighted", "strict"))
    parser.add_argument("--solver", default="proxqp", choices=("proxqp", "daqp"))
    parser.add_argument("--formulation", default="eliminated", choices=("eliminated", "full"))
    parser.add_argument("--child", type=int, dest="steps", help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.steps is not None:
        _steps(arguments)
        return 0
    missing = [tool for tool in ("valgrind", "callgrind_annotate") if shutil.which(tool) is None]
    if missing:
        print(f"error: {', '.join(missing)} not found; install Debian's valgrind", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="poise_profile_") as name:
        short = _profile(arguments, SHORT, Path(name))
        long = _profile(arguments, LONG, Path(name))
    per_step = {
        label: (long.get(label, 0) - short.get(label, 0)) / (LONG - SHORT)
        for label in set(short) | set(long)
    }
    total = sum(per_step.values())
    case = (
        f"{arguments.contacts}, {arguments.priority}, {arguments.formulation}, {arguments.solver}"
    )
    print(f"instructions per control step (reach, {case}): {total:,.0f}")
    for label, count in sorted(per_step.items(), key=lambda item: -item[1]):
        if count > 0:
            print(f"  {label:32s} {count:12,.0f}  {100 * count / total:5.1f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
