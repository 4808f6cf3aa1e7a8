# SPDX-License-Identifier: MIT
"""Bad input from Python raises magex.Error's subclass for its kind, with the CLI's message."""
import os
import tempfile
import unittest

from support import cli_error, magex

EVAL = ["eval", "--trials", "1", "--agents", "1", "--no-wall-time", "-q"]


class Errors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.world = magex.generate_floorplan(seed=1)
        cls.out = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.out.cleanup()

    def run_cli(self, *args):
        return cli_error(*EVAL, "--out", os.path.join(self.out.name, "eval"), *args)

    def test_the_classes_derive_from_magex_error(self):
        for cls in (magex.InputError, magex.ConfigError, magex.PlanningError):
            self.assertTrue(issubclass(cls, magex.Error))
        self.assertTrue(issubclass(magex.Error, RuntimeError))
        self.assertTrue(issubclass(magex.ConfigError, ValueError))

    def test_a_missing_map_file_is_an_input_error_with_the_cli_message(self):
        path = os.path.join(self.out.name, "missing.png")
        expected = self.run_cli("--map", path, "--planners", "hungarian")
        with self.assertRaises(magex.InputError) as e:
            magex.load_map(path)
        self.assertEqual(str(e.exception), expected)
        self.assertIn("missing.png", expected)
        self.assertEqual(e.exception.path, path)

    def test_a_corrupt_png_is_an_input_error_with_the_cli_message(self):
        path = os.path.join(self.out.name, "corrupt.png")
        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\nnot a png at all")
        expected = self.run_cli("--map", path, "--planners", "hungarian")
        with self.assertRaises(magex.InputError) as e:
            magex.load_map(path, downsample=2)
        self.assertEqual(str(e.exception), expected)

    def test_an_unknown_planner_is_a_config_error_with_the_cli_message(self):
        expected = self.run_cli("--planners", "hungarain")
        self.assertIn("unknown planner 'hungarain'", expected)
        with self.assertRaises(magex.ConfigError) as e:
            magex.run_trial(self.world, "hungarain", agents=1)
        self.assertEqual(str(e.exception), expected)
        env = magex.Environment()
        with self.assertRaises(magex.ConfigError) as e:
            magex.Planner(env, "hungarain")
        self.assertEqual(str(e.exception), expected)

    def test_an_option_out_of_range_names_the_option_as_the_cli_does(self):
        expected = self.run_cli("--planners", "hungarian", "--explored-fraction", "0")
        self.assertEqual(expected, "option '--explored-fraction' = 0: must be in (0, 1]")
        with self.assertRaises(magex.ConfigError) as e:
            magex.Environment(explored_fraction=0)
        self.assertEqual(str(e.exception), expected)
        self.assertEqual(e.exception.key, "explored_fraction")
        self.assertEqual(e.exception.value, "0")
        with self.assertRaises(magex.ConfigError) as e:
            magex.run_trial(self.world, "hungarian", agents=1, explored_fraction=0)
        self.assertEqual(str(e.exception), expected)

    def test_a_segmenter_parameter_out_of_range_names_the_option(self):
        expected = self.run_cli("--planners", "hungarian", "--seg-density", "2")
        with self.assertRaises(magex.ConfigError) as e:
            magex.load_map(seg_density=2)
        self.assertEqual(str(e.exception), expected)

    def test_a_start_in_a_wall_is_a_planning_error_with_the_cli_message(self):
        expected = cli_error("run", "--start", "0", "0", "--out",
                             os.path.join(self.out.name, "run"), "-q")
        env = magex.Environment()
        with self.assertRaises(magex.PlanningError) as e:
            env.reset(self.world, 2, start=(0, 0))
        self.assertEqual(str(e.exception), expected)
        with self.assertRaises(magex.PlanningError) as e:
            env.reset(self.world, 2, start=(500, 3))
        self.assertIn("is off the map 'generated-1-120x100'", str(e.exception))

    def test_an_action_the_turn_does_not_allow_is_a_planning_error_naming_the_agent(self):
        env = magex.Environment()
        obs, info = env.reset(self.world, 2, seed=3)
        with self.assertRaises(magex.PlanningError) as e:
            env.step([env.num_nodes + 5])
        self.assertIn("agent", str(e.exception))

    def test_an_unknown_keyword_is_a_config_error(self):
        with self.assertRaises(magex.ConfigError) as e:
            magex.Environment(sensor_rang=3)
        self.assertIn("unknown keyword 'sensor_rang'", str(e.exception))

    def test_stepping_before_reset_is_a_planning_error(self):
        with self.assertRaises(magex.PlanningError):
            magex.Environment().step([0])


if __name__ == "__main__":
    unittest.main()
