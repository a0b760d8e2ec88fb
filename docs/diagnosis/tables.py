#!/usr/bin/env python3
"""Markdown factor tables for docs/study.md from the diagnostic-subset studies."""
import os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lib import f, med, load, good, crit, stats
runs=[tuple(a.split("::")) for a in sys.argv[1:]]
print("| step | success % (>= 10 inliers) | of them wrong % | correct estimates % (any criterion) | >= 5 inliers within 5 deg / 2 m of the prior: success % (wrong %) | keypoints (median, per submap) | true matches / matches (median) | repeatability across the loop closure | overlap at truth | r (m) | points per submap |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for name,path in runs:
    R=load(path); n,s,c=stats(R); n2,s2,c2=stats(R,5,(5,2))
    anyc=sum(good(r) for r in R)
    print(f"| {name} | {100*s/n:.1f} | {100*(s-c)/max(s,1):.0f} | {100*anyc/n:.1f} | {100*s2/n:.1f} ({100*(s2-c2)/max(s2,1):.0f}) | {med([f(r['source_keypoints']) for r in R]):.0f} | "
          f"{med([f(r['true_matches']) for r in R]):.0f} / {med([f(r['correspondences']) for r in R]):.0f} | {med([f(r['keypoint_repeatability_true']) for r in R]):.2f} | "
          f"{med([f(r['overlap_true']) for r in R]):.2f} | {f(R[0]['resolution_m']):.4f} | {med([f(r['source_points']) for r in R]):.0f} |")
print()
pairs=[("ISS","USC"),("ISS","PFH"),("SIFT3D","USC"),("Harris3D","USC"),("SUSAN3D","PFH"),("Curvature3D","SHOT"),("ISS","SHOT"),("Curvature3D","PFH")]
print("| pair | " + " | ".join(n for n,_ in runs) + " |")
print("|---|" + "---|"*len(runs))
for d,e in pairs:
    cells=[]
    for name,path in runs:
        R=[r for r in load(path) if r["detector"]==d and r["descriptor"]==e]
        if not R: cells.append("–"); continue
        n,s,c=stats(R); n2,s2,c2=stats(R,5,(5,2))
        tm=med([f(r['true_matches']) for r in R]); rep=med([f(r['keypoint_repeatability_true']) for r in R])
        cells.append(f"{100*s/n:.0f} ({100*c/n:.0f}) / {100*s2/n:.0f} ({100*c2/n:.0f}); tm {tm:.0f}, rep {rep:.2f}")
    print(f"| {d} + {e} | " + " | ".join(cells) + " |")
