#!/usr/bin/env python3
"""Per-map ratio magdqn/hungarian of mean distance per agent from a summary.csv; counts failing cells."""
import csv, sys
from collections import defaultdict
rows = list(csv.DictReader(open(sys.argv[1])))
m = defaultdict(dict)
for r in rows:
    if r['metric'] != 'mean_distance': continue
    m[(r['map'], int(r['agents']))][r['planner']] = float(r['mean'])
maps = sorted({k[0] for k in m if k[0] != 'all'})
fails = 0
for mp in maps + ['all']:
    cells = []
    for a in range(1, 11):
        d = m.get((mp, a))
        if not d or 'magdqn' not in d: cells.append('  -  '); continue
        r = d['magdqn'] / d['hungarian']
        bad = (r > 1.0 if a >= 4 else r > 1.05)
        if bad and mp != 'all': fails += 1
        cells.append(f"{r:.3f}{'*' if bad else ' '}")
    print(f"{mp:12s} " + " ".join(cells))
print("fails", fails)
