#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The vector environment: N episodes of random decisions stepped one environment after the
other, then by one VectorEnvironment call per step on 1 and 2 threads; prints the median time of
each over REPEATS runs and checks that all three give the same episodes.

Run from the repository root after `make build`:  examples/python/vector_env.py [team|sequential]
"""
import pathlib
import statistics
import sys
import time

try:
    import magex
except ImportError:  # not installed: the module `make build` puts in build/release/python
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "build/release/python"))
    import magex
import numpy as np

N, AGENTS, REPEATS = 8, 4, 5
world = magex.generate_floorplan(seed=1)
rule = sys.argv[1] if len(sys.argv) > 1 else "team"  # the decision rule

def act(rng, info):
    valid = np.flatnonzero(info["valid"])
    rows = len(info["agents"])
    if info["distinct"]:
        picks = rng.permutation(valid)[:rows]
        return np.concatenate([picks, -np.ones(rows - len(picks), dtype=int)])
    return rng.choice(valid, rows)

def one_by_one():
    envs = [magex.Environment(decision=rule) for _ in range(N)]
    rngs = [np.random.default_rng(i) for i in range(N)]
    infos = [e.reset(world, AGENTS, seed=i)[1] for i, e in enumerate(envs)]
    steps = 0
    while not all(e.done for e in envs):
        for i, e in enumerate(envs):
            if not e.done:
                infos[i] = e.step(act(rngs[i], infos[i]))[4]
                steps += 1
    return steps, [e.result["mean_distance"] for e in envs]

def vector(threads):
    vec = magex.VectorEnvironment(N, threads=threads, decision=rule)
    rngs = [np.random.default_rng(i) for i in range(N)]
    _, infos = vec.reset(world, AGENTS, list(range(N)))
    steps = 0
    while not all(vec.done()):
        done = vec.done()
        out = vec.step([None if d else act(rngs[i], infos[i]) for i, d in enumerate(done)])
        for i, o in enumerate(out):
            if o is not None:
                infos[i] = o[4]
                steps += 1
    return steps, [vec.result(i)["mean_distance"] for i in range(N)]

reference = one_by_one()  # also builds the map's shared context before the timing
for name, f in [("one by one", one_by_one), ("vector, 1 thread", lambda: vector(1)),
                ("vector, 2 threads", lambda: vector(2))]:
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        steps, d = f()
        times.append(time.perf_counter() - t0)
        assert (steps, d) == reference, "the episodes differ"
    median = statistics.median(times)
    print(f"{rule:10s} {name:18s} median {median:.3f} s over {REPEATS} runs, {steps} steps, "
          f"{steps / median:.0f} steps/s, mean distance {np.mean(d):.1f}")
