# SPDX-License-Identifier: MIT
"""Results from Python equal the CLI's: `magex eval --trials 1 --agents 4 --planners hungarian
--no-wall-time` on the generated floor plan, and the same trial from Python, twice: through
magex.run_trial (the trial runner the CLI uses) and through the environment, a Python loop that
asks the Hungarian planner at every turn. The trials.csv row is compared field by field. And the
rollout planner, which follows the episode on its own copy of the simulation: `magex run --planner
rollout --agents 3` on a small generated plan gives the row of a Python loop that asks it at every
turn."""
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


class RolloutIdentity(unittest.TestCase):
    """magex run --planner rollout against the environment loop asking magex.Planner(env,
    "rollout"): the same row, field by field, for two seeds (three agents: its candidates send
    two agents to one node at some events, which env.step takes with shared=True)."""

    def cli_row(self, seed):
        with tempfile.TemporaryDirectory() as out:
            cli("run", "--planner", "rollout", "--agents", "3", "--map-seed", "3", "--map-size",
                "60x50", "--seed", str(seed), "--out", out, "-q")
            with open(pathlib.Path(out) / "trials.csv", newline="") as f:
                rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 1)
        return rows[0]

    def test_an_environment_loop_asking_rollout_gives_the_run_row(self):
        world = magex.generate_floorplan(seed=3, width=60, height=50)
        for seed in (5, 11):
            with self.subTest(seed=seed):
                cli_row = self.cli_row(seed)
                start = magex.trial_start(world, seed=seed, trial=0)
                self.assertEqual(start, (int(cli_row["start_x"]), int(cli_row["start_y"])))
                env = magex.Environment(decision="team")
                rollout = magex.Planner(env, "rollout")
                env.reset(world, 3, start=start)
                shared_turns = 0
                while not env.done:
                    # Asked twice in a turn, a planner gives its one answer (it plans once).
                    self.assertEqual(len(rollout.assignments()), len(rollout.assignments()))
                    action = rollout.act()
                    chosen = [a for a in action if a >= 0]
                    shared_turns += len(set(chosen)) < len(chosen)
                    env.step(action, shared=True)
                result = env.result
                got = {"map": world.name, "planner": "rollout", "agents": 3, "trial": 0,
                       "seed": seed, "mean_distance": result["mean_distance"],
                       "makespan": result["makespan"], "coverage": result["coverage"],
                       "decisions": result["decisions"], "status": result["status"]}
                for field, value in got.items():
                    with self.subTest(field=field):
                        self.assertEqual(as_csv(field, value), cli_row[field])
                row = magex.run_trial(world, "rollout", agents=3, trial=0, seed=seed)
                self.assertEqual(result["mean_distance"], row["mean_distance"])
                self.assertEqual(result["makespan"], row["makespan"])
                self.assertGreater(shared_turns, 0)  # the case that distinct turns refuse


if __name__ == "__main__":
    unittest.main()
