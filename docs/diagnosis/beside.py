#!/usr/bin/env python3
"""Side-by-side figures (issue 15) from a study's features.csv under a success criterion."""
import csv, json, sys
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
from lib import crit, good, f
P = json.load(open(__import__('os').environ.get('PAPER_TABLES', '../shared/reference/paper-tables.json')))['table_IV_percent_success_per_pair']
name = {'Lowe': 'Lowe3D', 'Curvature': 'Curvature3D', 'Tomasi': 'Tomasi3D'}
cols = P['columns']
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['status'] in ('ok', 'matching_failed', 'unsupported')]
K = int(sys.argv[2]); g = None if sys.argv[3] == 'none' else tuple(map(float, sys.argv[3].split('/')))
def rank(v):
    s = sorted(range(len(v)), key=lambda i: v[i]); r = [0]*len(v); i = 0
    while i < len(s):
        j = i
        while j+1 < len(s) and v[s[j+1]] == v[s[i]]: j += 1
        for k in range(i, j+1): r[s[k]] = (i+j)/2
        i = j+1
    return r
def spearman(a, b):
    ra, rb = rank(a), rank(b); n = len(a); ma = sum(ra)/n; mb = sum(rb)/n
    cov = sum((x-ma)*(y-mb) for x, y in zip(ra, rb)); va = sum((x-ma)**2 for x in ra); vb = sum((y-mb)**2 for y in rb)
    return cov/(va*vb)**0.5 if va and vb else float('nan')
ours = {}; wrong = {}
for det, prow in P['rows'].items():
    d = name.get(det, det)
    for c in cols:
        R = [r for r in rows if r['detector'] == d and r['descriptor'] == c and r['status'] != 'unsupported']
        n = len(R); s = sum(crit(r, K, g) for r in R); w = sum(crit(r, K, g) and not good(r) for r in R)
        ours[(det, c)] = 100*s/n if n else float('nan'); wrong[(det, c)] = (s, w)
pc = [P['rows'][d][i] for d in P['rows'] for i in range(len(cols))]
oc = [ours[(d, c)] for d in P['rows'] for c in cols]
mean = lambda v: sum(v)/len(v)
dets = list(P['rows']); pd = [mean(P['rows'][d]) for d in dets]; od = [mean([ours[(d, c)] for c in cols]) for d in dets]
pdesc = [mean([P['rows'][d][i] for d in dets]) for i in range(len(cols))]; odesc = [mean([ours[(d, c)] for d in dets]) for c in cols]
S = sum(v[0] for v in wrong.values()); W = sum(v[1] for v in wrong.values())
print(f"criterion: >= {K} inliers" + (f", within {g[0]:g} deg / {g[1]:g} m of the prior" if g else ", no prior gate"))
print(f"mean success over the 48 pairs: {mean(oc):.1f} % (paper {mean(pc):.1f} %); successes {S}, of them > 5 deg / 0.5 m from the truth {W} ({100*W/max(S,1):.1f} %)")
print("ISS row (" + " / ".join(cols) + "): " + " / ".join(f"{ours[('ISS', c)]:.1f}" for c in cols))
best = max(range(len(dets)), key=lambda i: od[i]); worst = min(range(len(dets)), key=lambda i: od[i])
print(f"best / worst detector: {name.get(dets[best], dets[best])} {od[best]:.1f} % / {name.get(dets[worst], dets[worst])} {od[worst]:.1f} %")
print(f"Curvature3D mean: {od[dets.index('Curvature')]:.1f} % (paper {pd[dets.index('Curvature')]:.1f} %)")
print("detector means: " + ", ".join(f"{name.get(d, d)} {v:.1f}" for d, v in zip(dets, od)))
print("descriptor means: " + ", ".join(f"{c} {v:.1f}" for c, v in zip(cols, odesc)))
print(f"Spearman detectors / descriptors / 48 cells: {spearman(pd, od):.2f} / {spearman(pdesc, odesc):.2f} / {spearman(pc, oc):.2f}")
