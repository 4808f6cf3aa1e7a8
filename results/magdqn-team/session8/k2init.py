#!/usr/bin/env python3
"""k2init.py MODEL OUT: the K = 1 one-unit model MODEL (models/magdqn.json) as a K = 2 network
that decides identically: Theta's T_0 block keeps MODEL's weights, the T_1 (L~) block is zero.
The session 8 runs k2ft-* start from it (`magex train --chebyshev-order 2 --model OUT`)."""
import json, sys

model = json.load(open(sys.argv[1]))
assert model['chebyshev_order'] == 1 and model['layer_widths'] == [1], 'needs K = 1, one unit'
f = model['input_features']
p = model['parameters']
model['chebyshev_order'] = 2
model['parameters'] = p[:f] + [0.0] * f + p[f:]
model['parameter_count'] = len(model['parameters'])
json.dump(model, open(sys.argv[2], 'w'))
