#!/usr/bin/env python3
"""pooled.py DIR...: MAG-DQN / Hungarian mean distance per agent per map and team size, pooling the
trials.csv of several evaluation folders (different start seeds); counts failing cells
(> 1 at 4-10 agents, > 1.05 at 1-3)."""
import csv, sys
from collections import defaultdict
s = defaultdict(lambda: defaultdict(float))
for d in sys.argv[1:]:
    for r in csv.DictReader(open(d + '/trials.csv')):
        s[(r['map'], int(r['agents']))][r['planner']] += float(r['mean_distance'])
        s[('all', int(r['agents']))][r['planner']] += float(r['mean_distance'])
fails = 0
for mp in sorted({k[0] for k in s if k[0] != 'all'}) + ['all']:
    cells = []
    for a in range(1, 11):
        d = s[(mp, a)]
        r = d['magdqn'] / d['hungarian']
        bad = r > 1.0 if a >= 4 else r > 1.05
        fails += bad and mp != 'all'
        cells.append(f"{r:.3f}{'*' if bad else ' '}")
    print(f"{mp:12s} " + " ".join(cells))
print("fails", fails)
