#!/usr/bin/env python3
"""compose.py K1 K2 OUT: a K = 2 network with two ReLU units on paper+territory+team (8 inputs)
whose units are the one unit of K1 (a K = 1 paper+territory model, models/magdqn.json) and the
one unit of K2 (a K = 2 paper+territory model, session 8's k2ft-lr0.003), with zero weight on
the two whole-graph columns (team size, unexplored fraction), so that training can learn to
switch either unit on or off with the team size. Q = prior + sum of the two units' head terms
+ the sum of their offsets, i.e. both rules at once at the start."""
import json, sys

a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
assert a['chebyshev_order'] == 1 and a['layer_widths'] == [1] and a['input_features'] == 6
assert b['chebyshev_order'] == 2 and b['layer_widths'] == [1] and b['input_features'] == 6
pa, pb = a['parameters'], b['parameters']
F, K, U = 8, 2, 2
theta = [[0.0] * U for _ in range(K * F)]  # row k F + f, column = unit
for f in range(6):
    theta[f][0] = pa[f]           # unit A: K1's T_0 weights
    theta[f][1] = pb[f]           # unit B: K2's T_0 ...
    theta[F + f][1] = pb[6 + f]   # ... and T_1 weights
params = [w for row in theta for w in row]
params += [pa[6], pb[12]]         # biases
params += [pa[7], pb[13]]         # head weights
params += [pa[8] + pb[14]]        # head offset
out = dict(a, feature_set='paper+territory+team', input_features=F, chebyshev_order=K,
           layer_widths=[U], input_prior=[0.0] * 4 + [-10.0] + [0.0] * 3,
           parameter_count=len(params), parameters=params)
json.dump(out, open(sys.argv[3], 'w'))
