#!/usr/bin/env python3
"""summary.py [RUN...]: for each run folder (default: all of session 7's; a path names a run
folder elsewhere, as session 8's), the failing cells of
its validation sets (> 1 at 4-10 agents, > 1.05 at 1-3; MAG-DQN / Hungarian mean distance per
agent per map and team size): seed 99 alone, seed 77 alone, pooled; the pooled three-map ratios
at 2-3 and at 4-10 agents; the failing pooled cells. Then the probe: lab_b at 6-10 agents for
the committed model with its nearest-other-distance weight scaled by 0, 0.5, 1 and 1.5 (only
when no run is named)."""
import csv, os, sys
from collections import defaultdict

here = os.path.dirname(os.path.abspath(__file__))


def load(dirs):
    s = defaultdict(lambda: defaultdict(float))
    for d in dirs:
        for r in csv.DictReader(open(os.path.join(d, 'trials.csv'))):
            for key in ((r['map'], int(r['agents'])), ('all', int(r['agents']))):
                s[key][r['planner']] += float(r['mean_distance'])
    return s


def ratio(s, key):
    return s[key]['magdqn'] / s[key]['hungarian']


def failing(s):
    return sorted(f"{m}:{a}:{ratio(s, (m, a)):.3f}" for (m, a) in s
                  if m != 'all' and ratio(s, (m, a)) > (1.0 if a >= 4 else 1.05))


runs = sys.argv[1:] or sorted(d for d in os.listdir(here)
                              if os.path.isdir(os.path.join(here, d)) and d != 'probe')
print('run | fails seed 99 | seed 77 | pooled | pooled, three maps, 2-3 / 4-10 agents | failing pooled cells')
for run in runs:
    folder = run if os.path.isdir(run) else os.path.join(here, run)
    sets = [os.path.join(folder, v) for v in ('validation', 'validation77')]
    have = [os.path.exists(os.path.join(d, 'trials.csv')) for d in sets]
    cols = [str(len(failing(load([d])))) if h else '-' for d, h in zip(sets, have)]
    if all(have):
        s = load(sets)
        a = [ratio(s, ('all', n)) for n in range(1, 11)]
        cols += [str(len(failing(s))), f"{min(a[1:3]):.2f}-{max(a[1:3]):.2f} / "
                 f"{min(a[3:]):.3f}-{max(a[3:]):.3f}", ' '.join(failing(s))]
    else:
        cols += ['-', '-', '-']
    print(' | '.join([os.path.basename(os.path.normpath(run))] + cols))

if sys.argv[1:]:
    sys.exit(0)
print('\nprobe: lab_b_scan, 30 pooled starts, agents 6-10')
for f in ('0.0', '0.5', '1.0', '1.5'):
    s = load([os.path.join(here, 'probe', 'do' + f, v) for v in ('v99', 'v77')])
    print(f"other-distance weight x {f}: " +
          ' '.join(f"{ratio(s, ('lab_b_scan', n)):.3f}" for n in range(6, 11)))
