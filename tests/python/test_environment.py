# SPDX-License-Identifier: MIT
"""The environment from Python: Gymnasium's reset and step, per-agent observations as arrays,
every planner by name acting on the environment's state, and the vector environment."""
import unittest

import numpy as np

from support import magex


def random_actions(rng, info):
    """A random choice per row: distinct valid nodes (joint and team turns), -1 when none left."""
    valid = np.flatnonzero(info["valid"])
    rows = len(info["agents"])
    picks = rng.permutation(valid)[:rows] if info["distinct"] else rng.choice(valid, rows)
    return np.concatenate([picks, -np.ones(rows - len(picks), dtype=int)]).astype(np.int32)


def play(env, world, agents, seed, policy):
    """Plays an episode; returns the result and the per-step tuples' rewards."""
    obs, info = env.reset(world, agents, seed=seed)
    rewards = []
    while not env.done:
        obs, r, terminated, truncated, info = env.step(policy(obs, info))
        rewards.append(r)
    return env.result, rewards


class Environment(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.world = magex.generate_floorplan(seed=3, width=60, height=50)

    def test_reset_gives_the_first_turns_observations_and_info(self):
        env = magex.Environment(features="paper", decision="sequential")
        obs, info = env.reset(self.world, 3, seed=5)
        n, f = self.world.num_nodes, env.feature_count
        self.assertEqual(f, 4)  # the paper's one-hot node state
        self.assertEqual(env.num_nodes, n)
        self.assertEqual(obs.shape, (1, n, f))
        self.assertEqual(obs.dtype, np.float32)
        np.testing.assert_array_equal(obs.sum(axis=2), np.ones((1, n)))  # one-hot per node
        self.assertEqual(list(info["agents"]), [0])
        self.assertEqual(info["valid"].dtype, np.bool_)
        self.assertEqual(info["valid"].shape, (n,))
        self.assertTrue(info["valid"].any())
        self.assertEqual(info["closed"], [])
        self.assertEqual(info["time"], 0.0)
        # The start is drawn by the seed: every agent is there, and its node reads 'this agent'.
        x, y = env.start
        self.assertEqual(self.world.grid[y, x], 1)
        np.testing.assert_array_equal(env.positions, [[x, y]] * 3)
        self.assertEqual(obs[0, self.world.labels[y, x], 3], 1.0)

    def test_step_returns_gymnasium_tuples_until_the_episode_ends(self):
        env = magex.Environment(decision="joint", reward="team")
        rng = np.random.default_rng(1)
        obs, info = env.reset(self.world, 3, seed=2)
        total = np.zeros(3)
        ended = np.zeros(3, dtype=bool)
        steps = 0
        while not env.done:
            obs, rewards, terminated, truncated, info = env.step(random_actions(rng, info))
            steps += 1
            self.assertEqual(rewards.shape, (3,))
            self.assertEqual(terminated.dtype, np.bool_)
            total += rewards
            ended |= terminated | truncated
            closed_sum = np.zeros(3)
            for t in info["closed"]:
                closed_sum[t["agent"]] += t["reward"]
            np.testing.assert_allclose(rewards, closed_sum)
            if not env.done:
                self.assertEqual(obs.shape, (len(info["agents"]), env.num_nodes, env.feature_count))
        self.assertGreater(steps, 3)
        self.assertEqual(obs.shape[0], 0)
        self.assertTrue(ended.all())  # every agent's last transition closed at the end
        result = info["result"]
        self.assertEqual(result["mean_distance"], env.result["mean_distance"])
        np.testing.assert_array_equal(result["agent_distance"], env.result["agent_distance"])
        self.assertEqual(result["status"], "ok")
        self.assertEqual(result["coverage"], 1.0)
        self.assertTrue(env.detected[self.world.grid == 1].all())
        self.assertTrue(env.explored.all())
        self.assertAlmostEqual(result["mean_distance"], result["agent_distance"].mean())

    def test_the_same_seed_and_choices_give_the_same_episode(self):
        def run():
            rng = np.random.default_rng(7)
            return play(magex.Environment(decision="team"), self.world, 4, 11,
                        lambda obs, info: random_actions(rng, info))
        (a, ra), (b, rb) = run(), run()
        self.assertEqual(a["mean_distance"], b["mean_distance"])
        self.assertEqual(a["decisions"], b["decisions"])
        np.testing.assert_array_equal(np.array(ra), np.array(rb))

    def test_observations_are_copies_that_later_steps_leave_alone(self):
        env = magex.Environment(decision="sequential")
        obs, info = env.reset(self.world, 2, seed=1)
        first = obs.copy()
        env.step([int(np.flatnonzero(info["valid"])[0])])
        np.testing.assert_array_equal(obs, first)

    def test_every_planner_acts_on_the_environments_state(self):
        for name in magex.planners():
            with self.subTest(planner=name):
                env = magex.Environment(decision="team")
                planner = magex.Planner(env, name)
                self.assertEqual(planner.name, name)
                obs, info = env.reset(self.world, 2, seed=4)
                action = planner.act()
                self.assertEqual(action.shape, (len(info["agents"]),))
                self.assertTrue(all(a == -1 or 0 <= a < env.num_nodes for a in action))
                for agent, (x, y) in planner.assignments():
                    self.assertIn(agent, range(2))
                    self.assertEqual(self.world.grid[y, x], 1)

    def test_the_shipped_model_finishes_an_episode_mixed_with_random_decisions(self):
        self.assertTrue(magex.product_model_path().endswith("magdqn.json"))
        env = magex.Environment(decision="team")
        learned = magex.Planner(env, "magdqn")
        rng = np.random.default_rng(3)
        obs, info = env.reset(self.world, 3, seed=6)
        turn = 0
        while not env.done:
            action = learned.act() if turn % 2 == 0 else random_actions(rng, info)
            # The learned planner answers the idle agents; the others keep their targets.
            obs, rewards, terminated, truncated, info = env.step(action)
            turn += 1
        self.assertEqual(env.result["status"], "ok")

    def test_hungarian_in_the_environment_matches_its_trial(self):
        env = magex.Environment(decision="team")
        hungarian = magex.Planner(env, "hungarian")
        start = magex.trial_start(self.world, seed=0, trial=2)
        for _ in range(2):  # a planner follows every reset
            env.reset(self.world, 3, start=start)
            while not env.done:
                env.step(hungarian.act())
            row = magex.run_trial(self.world, "hungarian", agents=3, trial=2, seed=0)
            self.assertEqual(env.result["mean_distance"], row["mean_distance"])
            self.assertEqual(env.result["decisions"], row["decisions"])

    def test_a_planner_made_after_reset_is_refused(self):
        env = magex.Environment()
        env.reset(self.world, 1, seed=0)
        with self.assertRaises(magex.PlanningError):
            magex.Planner(env, "hungarian")


class VectorEnvironment(unittest.TestCase):
    def test_stepping_together_over_threads_gives_each_environments_own_episode(self):
        world = magex.generate_floorplan(seed=3, width=60, height=50)
        seeds = [1, 2, 3, 4]
        vec = magex.VectorEnvironment(len(seeds), threads=2, decision="sequential")
        rngs = [np.random.default_rng(s) for s in seeds]
        obs, infos = vec.reset(world, 3, seeds)
        self.assertEqual(len(obs), len(seeds))
        log = [[] for _ in seeds]
        while not all(vec.done()):
            actions = [None if d else random_actions(rngs[i], infos[i])
                       for i, d in enumerate(vec.done())]
            for i, a in enumerate(actions):
                if a is not None:
                    log[i].append(a)
            out = vec.step(actions)
            for i, o in enumerate(out):
                if o is not None:
                    infos[i] = o[4]
        for i, seed in enumerate(seeds):
            env = magex.Environment(decision="sequential")
            env.reset(world, 3, seed=seed)
            for a in log[i]:
                env.step(a)
            self.assertTrue(env.done)
            self.assertEqual(env.result["mean_distance"], vec.result(i)["mean_distance"])

    def test_bad_arguments_are_config_errors(self):
        world = magex.generate_floorplan(seed=3, width=60, height=50)
        vec = magex.VectorEnvironment(2)
        with self.assertRaises(magex.ConfigError):
            vec.reset(world, 2, [1])
        with self.assertRaises(magex.ConfigError):
            magex.VectorEnvironment(0)


if __name__ == "__main__":
    unittest.main()
