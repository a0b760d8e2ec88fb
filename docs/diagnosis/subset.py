#!/usr/bin/env python3
"""Diagnostic subset of a paper-preset dataset: chosen loop closures, submap files by absolute path."""
import json, os, sys
LCS = "lc000 lc001 lc002 lc006 lc007 lc008 lc012 lc013 lc014 lc015 lc016 lc023 lc024 lc029 lc030 lc035 lc036 lc037 lc048 lc049 lc064 lc065 lc066 lc067".split()
src, dst = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else len(LCS)
keep = LCS[:n] if n >= len(LCS) else LCS[::max(1, len(LCS)//n)][:n]
m = json.load(open(os.path.join(src, "manifest.json")))
lcs = [l for l in m["loop_closures"] if l["id"] in keep]
ids = {l["source"] for l in lcs} | {l["target"] for l in lcs}
subs = [dict(s, file=os.path.abspath(os.path.join(src, s["file"]))) for s in m["submaps"] if s["id"] in ids]
m["submaps"], m["loop_closures"] = subs, lcs
m["name"] = m.get("name", "") + " (diagnostic subset)"
os.makedirs(dst, exist_ok=True)
json.dump(m, open(os.path.join(dst, "manifest.json"), "w"), indent=1)
print(len(lcs), "loop closures:", " ".join(sorted(l["id"] for l in lcs)))
for l in lcs: print(l["id"], l.get("section"), l.get("reference_category"))
