#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""magex from Python in a few lines: one episode with the Hungarian planner and one with a random
policy, four agents from the same start on the generated office floor plan, each printing its
mean distance per agent (the paper's metric, in cells).

Run from the repository root after `make build`:  examples/python/quickstart.py
(or /usr/bin/python3 examples/python/quickstart.py; docs/python.md)."""
import pathlib
import sys

try:
    import magex
except ImportError:  # not installed: the module `make build` puts in build/release/python
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "build/release/python"))
    import magex
import numpy as np

AGENTS = 4
SEED = 0

world = magex.generate_floorplan(seed=1)  # the CLI's default map, 120 x 100 cells
print(f"{world}: {world.free_count} free cells, {len(world.edges)} graph edges")

# Hungarian: under the team rule every agent chooses again at each decision event; the planner
# watches the environment and answers each turn with a node per agent.
env = magex.Environment(decision="team")
hungarian = magex.Planner(env, "hungarian")
obs, info = env.reset(world, AGENTS, seed=SEED)
while not env.done:
    obs, rewards, terminated, truncated, info = env.step(hungarian.act())
print(f"hungarian: {env.result['mean_distance']:.1f} cells per agent "
      f"({env.result['decisions']} decisions, coverage {env.result['coverage']:.3f})")

# A random policy: under the paper's sequential rule one idle agent chooses per turn, here a
# node drawn uniformly from the turn's valid nodes.
rng = np.random.default_rng(SEED)
env = magex.Environment(decision="sequential")
obs, info = env.reset(world, AGENTS, seed=SEED)
while not env.done:
    action = [rng.choice(np.flatnonzero(info["valid"]))]  # one row: the agent info["agents"][0]
    obs, rewards, terminated, truncated, info = env.step(action)
print(f"random:    {env.result['mean_distance']:.1f} cells per agent "
      f"({env.result['decisions']} decisions, coverage {env.result['coverage']:.3f})")
