# SPDX-License-Identifier: MIT
"""Results from Python equal the CLI's: `magex eval --trials 1 --agents 4 --planners hungarian
--no-wall-time` on the generated floor plan, and the same trial from Python, twice: through
magex.run_trial (the trial runner the CLI uses) and through the environment, a Python loop that
asks the Hungarian planner at every turn. The trials.csv row is compared field by field."""
import csv
import pathlib
import tempfile
import unittest

from support import cli, magex

FIELDS = ["map", "planner", "agents", "trial", "seed", "start_x", "start_y", "mean_distance",
          "makespan", "lower_bound", "coverage", "decisions", "wall_s", "status", "explored_rule"]
# trials.csv's fixed precision (FORMATS.md): 4 decimals, 6 for coverage.
PRECISION = {"mean_distance": 4, "makespan": 4, "lower_bound": 4, "coverage": 6}


def as_csv(field, value):
    if value is None:
        return ""
    if field in PRECISION:
        return f"{value:.{PRECISION[field]}f}"
    return str(value)


class CliIdentity(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory() as out:
            cli("eval", "--trials", "1", "--agents", "4", "--planners", "hungarian",
                "--no-wall-time", "--out", out, "-q")
            with open(pathlib.Path(out) / "trials.csv", newline="") as f:
                rows = list(csv.DictReader(f))
        assert len(rows) == 1, rows
        cls.cli_row = rows[0]
        cls.world = magex.generate_floorplan()  # the CLI's map without --map

    def test_header_is_the_rows_fields(self):
        self.assertEqual(list(self.cli_row.keys()), FIELDS)

    def test_run_trial_gives_the_cli_row_field_by_field(self):
        row = magex.run_trial(self.world, "hungarian", agents=4, trial=0, seed=0)
        for field in FIELDS:
            with self.subTest(field=field):
                self.assertEqual(as_csv(field, row[field]), self.cli_row[field])

    def test_an_environment_loop_asking_the_planner_gives_the_cli_row(self):
        start = magex.trial_start(self.world, seed=0, trial=0)
        self.assertEqual(start, (int(self.cli_row["start_x"]), int(self.cli_row["start_y"])))
        env = magex.Environment(decision="team")
        hungarian = magex.Planner(env, "hungarian")
        obs, info = env.reset(self.world, 4, start=start)
        turns = 0
        while not env.done:
            obs, rewards, terminated, truncated, info = env.step(hungarian.act())
            turns += 1
        self.assertGreater(turns, 1)
        result = env.result
        got = {"mean_distance": result["mean_distance"], "makespan": result["makespan"],
               "coverage": result["coverage"], "decisions": result["decisions"],
               "status": result["status"],
               "lower_bound": magex.lower_bound(self.world, start)}
        for field, value in got.items():
            with self.subTest(field=field):
                self.assertEqual(as_csv(field, value), self.cli_row[field])
        # And exactly, not only to the printed precision: the trial runner's doubles.
        row = magex.run_trial(self.world, "hungarian", agents=4)
        self.assertEqual(result["mean_distance"], row["mean_distance"])
        self.assertEqual(result["makespan"], row["makespan"])


if __name__ == "__main__":
    unittest.main()
