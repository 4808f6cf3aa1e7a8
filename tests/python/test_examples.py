# SPDX-License-Identifier: MIT
"""The examples run from the repository root as a user runs them (the shebang's interpreter, no
environment variables): quickstart.py, and a ten-step version of train_torch.py."""
import os
import re
import subprocess
import unittest

from support import ROOT

try:
    import torch  # noqa: F401
    HAVE_TORCH = True
except ImportError:
    HAVE_TORCH = False


def run_example(*args):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("MAGEX_", "PYTHON"))}
    # The examples find build/release/python on their own; a build elsewhere is passed on.
    module_dir = os.environ.get("MAGEX_PYTHON_DIR")
    default_dir = os.path.realpath(ROOT / "build/release/python")
    if module_dir and os.path.realpath(module_dir) != default_dir:
        env["PYTHONPATH"] = module_dir
    p = subprocess.run([str(ROOT / "examples/python" / args[0]), *args[1:]], cwd=ROOT, env=env,
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError(f"{args[0]} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p.stdout


class Examples(unittest.TestCase):
    def test_quickstart_prints_both_mean_distances(self):
        out = run_example("quickstart.py")
        distances = {}
        for name in ("hungarian", "random"):
            m = re.search(rf"^{name}: +([0-9.]+) cells per agent .*coverage 1.000\)$", out, re.M)
            self.assertIsNotNone(m, out)
            distances[name] = float(m.group(1))
        self.assertLess(distances["hungarian"], distances["random"])

    @unittest.skipUnless(HAVE_TORCH, "PyTorch (python3-torch) is not installed")
    def test_train_torch_runs_ten_steps_and_prints_its_ratio_to_hungarian(self):
        out = run_example("train_torch.py", "--steps", "10", "--eval-starts", "1")
        self.assertRegex(out, r"step +10: ")
        m = re.search(r"ratio to hungarian ([0-9.]+)$", out, re.M)
        self.assertIsNotNone(m, out)
        self.assertGreater(float(m.group(1)), 0.0)


if __name__ == "__main__":
    unittest.main()
