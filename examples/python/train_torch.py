#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Trains a small PyTorch policy on the magex environment and prints its ratio to Hungarian.

The policy scores every region-graph node from the node features of the acting agent
(paper+territory: the one-hot node state and two path distances) with one Chebyshev graph
convolution of order 2 over the map's scaled Laplacian (Defferrard, Bresson and Vandergheynst
2016, as MAG-DQN uses it), then a masked softmax over the turn's valid nodes. It is trained with
REINFORCE (Williams 1992) on the paper's sequential decisions: each decision's return is the
discounted sum (--gamma) of the rewards of that agent's transitions from it on (the reward
'distance': minus the agent's walking in mean edge lengths, plus the terminal bonus), less the
episode's mean return. Every training step is one episode from a new start on the generated
floor plan, then one Adam update.

After training, the greedy policy (argmax) and the Hungarian planner explore from the same
evaluation starts (`magex eval`'s trial starts of seed 0) and the ratio of their mean distances
per agent is printed: below 1 the policy walks less than Hungarian.

Run from the repository root after `make build`:
    examples/python/train_torch.py              # the default: 300 steps, a few minutes
    examples/python/train_torch.py --steps 10   # a quick check (the test runs this)
"""
import argparse
import pathlib
import sys
import time

try:
    import magex
except ImportError:  # not installed: the module `make build` puts in build/release/python
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "build/release/python"))
    import magex
import numpy as np
import torch


class ChebPolicy(torch.nn.Module):
    """Node scores from node features: ReLU(X W0 + L~ X W1), a hidden Chebyshev layer, then a
    second layer of order 2 down to one score per node."""

    def __init__(self, features, hidden=32):
        super().__init__()
        self.w0 = torch.nn.Linear(features, hidden)
        self.w1 = torch.nn.Linear(features, hidden, bias=False)
        self.v0 = torch.nn.Linear(hidden, 1)
        self.v1 = torch.nn.Linear(hidden, 1, bias=False)

    def forward(self, x, laplacian):
        h = torch.relu(self.w0(x) + laplacian @ self.w1(x))
        return (self.v0(h) + laplacian @ self.v1(h)).squeeze(-1)


def choose(policy, laplacian, obs, valid, greedy, generator=None):
    """A node for the turn's single row (sequential rule) and its log-probability."""
    scores = policy(torch.from_numpy(obs[0]), laplacian)
    scores = scores.masked_fill(~torch.from_numpy(valid), float("-inf"))
    dist = torch.distributions.Categorical(logits=scores)
    if greedy:
        node = torch.argmax(scores)
    else:
        node = torch.multinomial(dist.probs, 1, generator=generator)[0]
    return int(node), dist.log_prob(node)


def episode(env, policy, laplacian, world, agents, greedy, seed=None, start=None, generator=None,
            gamma=0.0):
    """Plays one episode; returns (log-probabilities, returns per decision, mean distance)."""
    obs, info = env.reset(world, agents, seed=seed, start=start)
    decisions = []  # (agent, log-probability), in order
    rewards = {a: [] for a in range(agents)}  # each agent's closed transitions' rewards, in order
    while not env.done:
        agent = int(info["agents"][0])
        with torch.set_grad_enabled(not greedy):
            node, logp = choose(policy, laplacian, obs, info["valid"], greedy, generator)
        decisions.append((agent, logp))
        obs, r, terminated, truncated, info = env.step([node])
        for t in info["closed"]:
            rewards[t["agent"]].append(t["reward"])
    # The k-th decision of an agent opened its k-th transition (every decision names a node).
    returns, seen = [], {a: 0 for a in range(agents)}
    for agent, _ in decisions:
        k = seen[agent]
        seen[agent] += 1
        returns.append(sum(r * gamma**i for i, r in enumerate(rewards[agent][k:])))
    return [lp for _, lp in decisions], returns, env.result["mean_distance"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="training episodes (updates)")
    parser.add_argument("--agents", type=int, default=4, help="team size")
    parser.add_argument("--eval-starts", type=int, default=5, help="evaluation starts")
    parser.add_argument("--lr", type=float, default=0.01, help="Adam learning rate")
    parser.add_argument("--gamma", type=float, default=0.5, help="discount per transition")
    parser.add_argument("--seed", type=int, default=1, help="seed of the network and the starts")
    args = parser.parse_args()
    if args.steps < 0 or args.agents < 1 or args.eval_starts < 1:
        parser.error("--steps must be >= 0, --agents and --eval-starts >= 1")

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    generator = torch.Generator().manual_seed(args.seed)
    world = magex.generate_floorplan(seed=1)
    laplacian = torch.tensor(world.scaled_laplacian(), dtype=torch.float32)
    env = magex.Environment(decision="sequential", features="paper+territory", reward="distance")
    policy = ChebPolicy(env.feature_count)
    optimiser = torch.optim.Adam(policy.parameters(), lr=args.lr)
    print(f"training on {world} with {args.agents} agents for {args.steps} episodes",
          flush=True)

    t0 = time.monotonic()
    for step in range(1, args.steps + 1):
        logps, returns, distance = episode(env, policy, laplacian, world, args.agents,
                                           greedy=False, seed=1000 * args.seed + step,
                                           generator=generator, gamma=args.gamma)
        g = torch.tensor(returns)
        advantage = (g - g.mean()) / (g.std() + 1e-6) if len(returns) > 1 else g * 0
        loss = -(torch.stack(logps) * advantage).sum()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        if step % max(1, args.steps // 10) == 0 or step == args.steps:
            print(f"  step {step:4d}: {distance:7.1f} cells per agent  "
                  f"({time.monotonic() - t0:.0f} s)", flush=True)

    learned, hungarian = [], []
    for trial in range(args.eval_starts):
        start = magex.trial_start(world, seed=0, trial=trial)
        learned.append(episode(env, policy, laplacian, world, args.agents, greedy=True,
                               start=start)[2])
        hungarian.append(magex.run_trial(world, "hungarian", agents=args.agents, trial=trial,
                                         seed=0)["mean_distance"])
    ratio = np.mean(learned) / np.mean(hungarian)
    print(f"greedy policy {np.mean(learned):.1f}, hungarian {np.mean(hungarian):.1f} cells per "
          f"agent over {args.eval_starts} starts: ratio to hungarian {ratio:.3f}")


if __name__ == "__main__":
    main()
