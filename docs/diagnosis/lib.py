#!/usr/bin/env python3
"""Shared helpers of the diagnosis scripts: read features.csv rows, the ground-truth "correct" test, a success criterion (K inliers, optional prior gate)."""
import csv, statistics as st, sys
def f(x):
    try: return float(x)
    except: return float("nan")
def med(v):
    v=[x for x in v if x==x]; return st.median(v) if v else float("nan")
def load(n):
    return [r for r in csv.DictReader(open(n)) if r["status"] in ("ok","matching_failed")]
def good(r): return r["coarse_estimated"]=="1" and f(r["coarse_rot_vs_truth_deg"])<=5 and f(r["coarse_trans_vs_truth_m"])<=0.5
def crit(r,K,g):
    s = r["coarse_estimated"]=="1" and f(r["inliers"])>=K
    if g: s = s and f(r["coarse_rot_vs_prior_deg"])<=g[0] and f(r["coarse_trans_vs_prior_m"])<=g[1]
    return s
def stats(rows,K=10,g=None):
    n=len(rows); s=sum(crit(r,K,g) for r in rows); c=sum(crit(r,K,g) and good(r) for r in rows)
    return n,s,c
