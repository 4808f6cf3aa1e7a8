#!/usr/bin/env python3
"""threshold.py HUNGARIAN SPARSE CROWDED: the switch threshold of session 9, chosen on the
selection set (selection.sh). Each run folder holds trials.csv on the same starts. For every
threshold c between the cells' crowding values (agents / region-graph nodes), each map and team
size takes CROWDED's distances when agents >= c x nodes and SPARSE's otherwise; the rule is the
fewest failing cells (ratio to Hungarian above 1.05 at 1-3 agents, above 1 at 4-10), then the
lowest mean ratio. Prints every candidate, then the chosen interval."""
import collections, csv, sys

NODES = {'lab_f_scan': 119, 'lab_b_scan': 48, 'lab_intel': 82}  # --crop --downsample 6


def totals(folder):
    out = collections.defaultdict(float)
    with open(folder + '/trials.csv') as f:
        for r in csv.DictReader(f):
            out[(r['map'], int(r['agents']))] += float(r['mean_distance'])
    return out


h, sparse, crowded = (totals(d) for d in sys.argv[1:4])
cells = sorted(h)
crowding = {k: k[1] / NODES[k[0]] for k in cells}
levels = sorted(set(crowding.values())) + [float('inf')]
best = None
for i, c in enumerate(levels):
    ratios = [(crowded[k] if crowding[k] >= c else sparse[k]) / h[k] for k in cells]
    fails = sum(r > (1.05 if k[1] <= 3 else 1.0) for k, r in zip(cells, ratios))
    mean = sum(ratios) / len(ratios)
    low = levels[i - 1] if i > 0 else 0.0
    print('crowded from %.4f (any c in (%.4f, %.4f]): %2d fails, mean %.4f' % (c, low, c, fails, mean))
    if best is None or (fails, mean) < best[:2]:
        best = (fails, mean, low, c)
print('chosen: c in (%.4f, %.4f], %d fails, mean ratio %.4f' % (best[2], best[3], best[0], best[1]))
