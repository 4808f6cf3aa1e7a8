#!/usr/bin/env python3
"""select.py HUNG_DIR SNAP_DIR...: ratio tables of magdqn (each SNAP_DIR/trials.csv) against hungarian (HUNG_DIR/trials.csv)
on the same starts; failing cells: > 1.05 at 1-3 agents, > 1.0 at 4-10."""
import csv, sys, collections
def load(d):
    out = collections.defaultdict(dict)
    for r in csv.DictReader(open(d + '/trials.csv')):
        out[(r['map'], int(r['agents']))][int(r['trial'])] = (float(r['mean_distance']), r['start_x'], r['start_y'])
    return out
h = load(sys.argv[1])
res = []
for d in sys.argv[2:]:
    q = load(d); fails = 0; ratios = []; bad = []
    for key in sorted(q):
        tq = q[key]; th = h[key]
        assert all(th[t][1:] == tq[t][1:] for t in tq), (d, key)
        r = sum(tq[t][0] for t in tq) / sum(th[t][0] for t in tq)
        ratios.append(r)
        lim = 1.05 if key[1] <= 3 else 1.0
        if r > lim: fails += 1; bad.append('%s%d:%.3f' % (key[0][4], key[1], r))
    res.append((fails, sum(ratios) / len(ratios), d, ' '.join(bad)))
for f, m, d, b in sorted(res):
    print('%2d %.4f %s  %s' % (f, m, d, b))
