# SPDX-License-Identifier: MIT
"""What the Python tests share: the module (from MAGEX_PYTHON_DIR, which ctest sets to the build's
python/ folder, else build/release/python), the program (MAGEX_CLI) and the shared maps."""
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, os.environ.get("MAGEX_PYTHON_DIR", str(ROOT / "build/release/python")))
import magex  # noqa: E402

CLI = os.environ.get("MAGEX_CLI", str(ROOT / "build/release/magex"))
SHARED_MAPS = pathlib.Path(os.environ.get("MAGEX_SHARED_DIR", str(ROOT.parent / "shared"))) / "maps"


def cli(*args, check=True):
    """Runs the magex program; returns the completed process (text output)."""
    return subprocess.run([CLI, *args], capture_output=True, text=True, check=check)


def cli_error(*args):
    """The CLI's error line for a command that must fail, without the 'error: ' prefix."""
    p = cli(*args, check=False)
    assert p.returncode != 0, f"magex {' '.join(args)} succeeded"
    lines = [l for l in p.stderr.splitlines() if l.startswith("error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("error: "):]
