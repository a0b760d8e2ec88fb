import csv,sys
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
from lib import load, crit, good
R=load(sys.argv[1])
gates=[None,(10,5),(5,2),(2,1)]
print("| min inliers | no gate | within 10 deg / 5 m | within 5 deg / 2 m | within 2 deg / 1 m |")
print("|---|---|---|---|---|")
for K in (3,5,10,20):
    cells=[]
    for g in gates:
        s=sum(crit(r,K,g) for r in R); c=sum(crit(r,K,g) and good(r) for r in R)
        cells.append(f"{100*s/len(R):.1f} ({100*(s-c)/max(s,1):.0f})")
    print(f"| {K} | "+" | ".join(cells)+" |")
anyc=sum(good(r) for r in R); print(f"\nCorrect estimates, whatever the criterion: {100*anyc/len(R):.1f} %.")
