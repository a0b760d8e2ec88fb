#!/usr/bin/env python3
"""Checks that no #include runs against the architecture in docs/architecture.md.

core areas form layers; an area may include its own headers and those of lower layers only
(a sub-area such as features/pcl belongs to its area and is private to it). Outside core:
report/ (Qt) sees core; widgets/scene sees core and no Qt; widgets sees core, report/ and
scene; app/ sees what its target links; core's public headers include Eigen and std only.
Prints every violation as FILE:LINE: what and why; exit 1 when there is any.
"""
import os
import re
import subprocess
import sys

LAYERS = [
    ["geometry"],
    ["base"],
    ["cloud"],
    ["io"],
    ["dataset", "raw"],
    ["sim", "submaps", "features", "alignment", "metrics"],
    ["pipeline", "graph"],
    ["study"],
    ["report"],
]
RANK = {area: i for i, layer in enumerate(LAYERS) for area in layer}
PUBLIC_OK = re.compile(r"^(Eigen/|[a-z_]+$)")  # <Eigen/...> and std headers like <vector>
QT_VTK = re.compile(r"^(Q[A-Za-z]+|qcustomplot\.h|vtk[A-Za-z0-9]+\.h|QVTK[A-Za-z]+\.h)$")


def core_area(path):
    m = re.match(r"core/(?:include/loopscope/core|src)/([^/]+)/", path)
    return m.group(1) if m else None


def included_area(inc):
    m = re.match(r"(?:loopscope/core/)?([a-z]+)/", inc)
    return m.group(1) if m and m.group(1) in RANK else None


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    os.chdir(root)
    files = subprocess.check_output(["git", "ls-files", "*.cpp", "*.hpp", "*.h"], text=True).split()
    problems = []
    inc_re = re.compile(r'^\s*#\s*include\s+([<"])([^>"]+)[>"]', re.M)
    for f in files:
        text = open(f, encoding="utf-8").read()
        for m in inc_re.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            quoted, inc = m.group(1) == '"', m.group(2)
            close = '"' if quoted else ">"
            where = f"{f}:{line}: #include {m.group(1)}{inc}{close}"
            if f.startswith("core/"):
                area = core_area(f)
                if QT_VTK.match(inc):
                    problems.append(f"{where}: core is Qt- and VTK-free")
                if f.startswith("core/include/") and not quoted and not PUBLIC_OK.match(inc):
                    problems.append(f"{where}: public core headers include Eigen and std only")
                if f.startswith("core/include/") and quoted and not inc.startswith("loopscope/core/"):
                    problems.append(f"{where}: public core headers include public core headers only")
                if quoted and area:
                    target = included_area(inc)
                    sub = re.match(r"(?:loopscope/core/)?([a-z]+)/([a-z]+)/", inc)
                    if target and target != area and RANK[target] >= RANK[area]:
                        problems.append(f"{where}: {area} (layer {RANK[area]}) may not include {target} "
                                        f"(layer {RANK[target]}); see docs/architecture.md")
                    if sub and sub.group(1) != area and sub.group(1) in ("features", "alignment"):
                        problems.append(f"{where}: {sub.group(1)}/{sub.group(2)} is private to {sub.group(1)}")
            elif f.startswith("report/"):
                if quoted and inc.startswith("loopscope/widgets/"):
                    problems.append(f"{where}: the report library does not depend on widgets")
            elif f.startswith("widgets/"):
                scene = "/scene/" in f
                if scene and (QT_VTK.match(inc) and not inc.startswith("vtk")):
                    problems.append(f"{where}: widgets/scene is plain VTK (no Qt)")
                if scene and quoted and inc.startswith("loopscope/widgets/") and "/scene/" not in inc:
                    problems.append(f"{where}: widgets/scene includes only scene headers")
                if quoted and not inc.startswith(("loopscope/", "ui_")) and not inc.endswith(".moc"):
                    problems.append(f"{where}: widgets include public headers only")
            elif f.startswith("app/"):
                if quoted and re.match(r"(base|cloud|features|alignment|io)/", inc):
                    problems.append(f"{where}: app/ uses core's public headers, not core/src")
                if f.startswith("app/batch/") and inc.startswith("loopscope/widgets/"):
                    problems.append(f"{where}: the batch CLI does not link the widgets")
    for p in problems:
        print(p)
    if problems:
        print(f"check-layering: {len(problems)} include(s) against docs/architecture.md")
        return 1
    print(f"check-layering: {len(files)} files, no include against the layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
