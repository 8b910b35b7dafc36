"""Where the project's files are (the repository, the built FMUs, the release
binaries), and what the example scripts share besides the FMUs: the CSV
writer of their tables and the check of a command-line choice."""

from __future__ import annotations

import argparse
import csv
import subprocess
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

#: The repository.
ROOT = Path(__file__).resolve().parents[2]
#: Where ``cargo fmu`` writes the FMUs and the systems (.ssp).
FMU_DIR = ROOT / "target" / "fmu"


def release_binary(name: str) -> Path:
    """The release build of the executable `name` of the Cargo package
    `name` (powernet, fmu-master), built if missing."""
    exe = ROOT / "target" / "release" / name
    if not exe.is_file():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", name, "--bin", name], cwd=ROOT, check=True)
    return exe


def write_csv(path: Path, rows: Sequence[Mapping[str, object]]) -> None:
    """Writes `rows` (dicts with the same keys) to the CSV file `path`, its
    directory created if needed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def check_choice(parser: argparse.ArgumentParser, option: str, value: str, choices: Iterable[str]) -> None:
    """Exits through ``parser.error``, worded as argparse words it, unless
    `value` of `option` is one of `choices` (which are known only once the
    other arguments have been read, e.g. from an FMU's model description)."""
    choices = list(choices)
    if value not in choices:
        parser.error(f"argument {option}: invalid choice: {value!r} (choose from {', '.join(map(repr, choices))})")
