#!/usr/bin/env python3
"""merge.py OUT A.json B.json ...: one single-layer ChebGcn whose Q is the mean of the inputs' Q."""
import json, sys
out, paths = sys.argv[1], sys.argv[2:]
ms = [json.load(open(p)) for p in paths]
F = ms[0]['input_features']
for m in ms:
    assert len(m['layer_widths']) == 1 and m['input_features'] == F
    assert m['feature_set'] == ms[0]['feature_set'] and m['input_prior'] == ms[0]['input_prior']
    assert m['decision'] == ms[0]['decision']
K = max(m['chebyshev_order'] for m in ms)
W = sum(m['layer_widths'][0] for m in ms)
n = len(ms)
theta = [[0.0] * W for _ in range(K * F)]
bias, head, c, col = [], [], 0.0, 0
for m in ms:
    k_i, w_i, p = m['chebyshev_order'], m['layer_widths'][0], m['parameters']
    for r in range(k_i * F):
        for j in range(w_i):
            theta[r][col + j] = p[r * w_i + j]
    off = k_i * F * w_i
    bias += p[off:off + w_i]
    head += [x / n for x in p[off + w_i:off + 2 * w_i]]
    c += p[off + 2 * w_i] / n
    col += w_i
merged = dict(ms[0])
merged['chebyshev_order'] = K
merged['layer_widths'] = [W]
merged['parameters'] = [x for row in theta for x in row] + bias + head + [c]
merged['parameter_count'] = len(merged['parameters'])
json.dump(merged, open(out, 'w'), indent=1)
