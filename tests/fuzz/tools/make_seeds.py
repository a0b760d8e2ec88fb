#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora into tests/fuzz/corpus (run once; the files are committed).

Each cloud / raw seed starts with the selector byte its target reads first (fuzz_cloud: 0 PCD,
1 PLY, 2 ASCII XYZ; fuzz_raw: 0 survey.json, 1 navigation, 2 frames, 3 loop events, 4 laser log;
fuzz_settings: 0 study config, 1 feature settings). Sources: small hand-made files, the
repository's corrupt-file tests, the resources' study configs, and (when given) a simulated raw
survey: `make_seeds.py RAW_DIR` (e.g. build/ci/test-output/demo-raw), and (when given) study
results folders for fuzz_results: `make_seeds.py [RAW_DIR] --results DIR...` (a shard and a merged
folder of a small study; their long tables are cut to a few rows).
"""
import json
import os
import struct
import sys
import zlib

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(os.path.dirname(here)))
corpus = os.path.join(os.path.dirname(here), "corpus")


def put(target, name, data):
    d = os.path.join(corpus, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def pcd_header(fields, size, typ, count, n, mode):
    return ("VERSION .7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
            "POINTS %d\nDATA %s\n" % (fields, size, typ, count, n, n, mode))


pts = [(0.1 * i, 0.05 * i * i % 1.0, 0.02 * i) for i in range(12)]
# PCD: ascii, binary, binary with rgb, and the lying headers of issue 21.
put("fuzz_cloud", "pcd_ascii", b"\0" + (pcd_header("x y z", "4 4 4", "F F F", "1 1 1", len(pts), "ascii") +
                                        "".join("%g %g %g\n" % p for p in pts)).encode())
put("fuzz_cloud", "pcd_binary", b"\0" + pcd_header("x y z", "4 4 4", "F F F", "1 1 1", len(pts), "binary").encode() +
    b"".join(struct.pack("<3f", *p) for p in pts))
put("fuzz_cloud", "pcd_binary_rgb", b"\0" + pcd_header("x y z rgb", "4 4 4 4", "F F F U", "1 1 1 1", len(pts),
                                                       "binary").encode() +
    b"".join(struct.pack("<3fI", *p, 0xff336699) for p in pts))
put("fuzz_cloud", "pcd_compressed_lie", b"\0" + pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 357913941,
                                                           "binary_compressed").encode() +
    struct.pack("<II", 8, 357913941 * 12) + b"x" * 8)
# PLY: ascii and binary, with colour and normals, and the 2^32 / wrap-around counts.
ply_head = ("ply\nformat %s 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n")
put("fuzz_cloud", "ply_ascii", b"\1" + (ply_head % ("ascii", len(pts)) +
                                        "".join("%g %g %g 10 20 30\n" % p for p in pts)).encode())
put("fuzz_cloud", "ply_binary", b"\1" + (ply_head % ("binary_little_endian", len(pts))).encode() +
    b"".join(struct.pack("<3f3B", *p, 10, 20, 30) for p in pts))
put("fuzz_cloud", "ply_count_2pow32", b"\1" + (ply_head % ("ascii", "4294967296")).encode() + b"0 0 0 1 2 3\n")
put("fuzz_cloud", "ply_count_wraps", b"\1" + (ply_head % ("binary_little_endian", "99999999999")).encode() + b"\0" * 15)
put("fuzz_cloud", "ply_grid_lie", b"\1" + ("ply\nformat ascii 1.0\nobj_info num_cols 512\nobj_info num_rows 400\n"
                                           "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                                           "end_header\n0 0 0\n1 1 1\n").encode())
put("fuzz_cloud", "xyz_plain", b"\2" + "".join("%g %g %g\n" % p for p in pts).encode())
put("fuzz_cloud", "xyz_header_rgb", b"\2" + ("x,y,z,r,g,b\n" + "".join("%g,%g,%g,1,2,3\n" % p for p in pts)).encode())
for name in ("corrupt.pcd", "truncated.pcd", "all_nan.pcd", "corrupt.ply", "truncated.ply"):
    with open(os.path.join(root, "tests", "data", name), "rb") as f:
        put("fuzz_cloud", "data_" + name.replace(".", "_"), (b"\0" if name.endswith("pcd") else b"\1") + f.read())

# Manifests: the docs' example shape, and the 100,000-deep unknown key that crashed every reader.
ident = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
manifest = {"schema_version": 1, "name": "seed", "submaps": [
    {"id": "a", "file": "submaps/a.pcd", "frame": "body@t=1.00", "timestamp": 1.0, "T_world_submap_est": ident},
    {"id": "b", "file": "submaps/b.pcd", "T_world_submap_est": ident, "T_world_submap_true": ident}],
    "loop_closures": [{"id": "lc000", "source": "a", "target": "b", "T_target_source_prior": ident,
                       "category": "structured", "notes": "x",
                       "verdict": {"decision": "accepted", "decided_by": "engineer", "reviewed": True}}]}
put("fuzz_manifest", "manifest", json.dumps(manifest, indent=1))
put("fuzz_manifest", "deep_unknown_key", '{"schema_version": 1, "submaps": [], "loop_closures": [], "x": ' +
    "[" * 100000 + "]" * 100000 + "}")

# Settings: the shipped study configs, a commented one, feature settings.
for name in ("demo-study.json", "paper-study.json", "paper-study-v1.json"):
    with open(os.path.join(root, "resources", name), "rb") as f:
        put("fuzz_settings", "study_" + name.replace(".", "_"), b"\0" + f.read())
put("fuzz_settings", "study_commented", b"\0" + b'{"profile": "scaled", // or pcl-defaults\n "detectors": ["ISS"],'
    b' /* block */ "pipeline": {"enabled": false}}')
put("fuzz_settings", "features", b"\1" + json.dumps({"profile": "scaled", "resolutionM": 0.05,
                                                     "ISS": {"salientRadiusM": 0.3}, "SHOT": {"radiusM": 0.5}}).encode())

# Correspondences: both forms.
rows = [(0.1 * i, 0.2 * i % 1, 0.3, 0.1 * i + 1, 0.2 * i % 1, 0.3) for i in range(20)]
put("fuzz_correspondences", "plain", "".join("%g,%g,%g,%g,%g,%g\n" % r for r in rows))
put("fuzz_correspondences", "match_out",
    "source_index,target_index,descriptor_distance,source_x,source_y,source_z,target_x,target_y,target_z\n" +
    "".join("%d,%d,0.5,%g,%g,%g,%g,%g,%g\n" % ((i, i) + r) for i, r in enumerate(rows)))

args = sys.argv[1:]
results = args[args.index("--results") + 1:] if "--results" in args else []
args = args[:args.index("--results")] if "--results" in args else args

# Study results folders for fuzz_results: each file as (index in the target's kFiles, 3-byte
# little-endian length, bytes). Tables and the per-loop-closure part's tables keep 12 rows.
RESULT_FILES = ["study.json", "summary.json", "run.json", "features.csv", "pipeline.csv", "repeatability.csv",
                "parts/lc-0000-lc000.json", "parts/submap-0000-lc000_target.json",
                "parts/submap-0001-lc000_source.json", "cells/lc000.csv", "topdown/lc000.csv", "shards/plan.json"]


def cut_rows(text, rows=12):
    return "".join(text.splitlines(True)[:rows])


for folder in results:
    packed = b""
    for i, name in enumerate(RESULT_FILES):
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            continue
        with open(path, "rb") as f:
            data = f.read()
        if name.endswith(".csv"):
            data = cut_rows(data.decode()).encode()
        elif name.startswith("parts/lc-"):
            part = json.loads(data)
            for key, value in part.items():
                if isinstance(value, str) and value.count("\n") > 12:
                    part[key] = cut_rows(value)
            data = json.dumps(part).encode()
        packed += bytes([i]) + struct.pack("<I", len(data))[:3] + data
    put("fuzz_results", os.path.basename(os.path.normpath(folder)), packed)

# Raw survey files from a simulated survey (cut short).
if args:
    raw = args[0]
    def head(path, lines):
        with open(os.path.join(raw, path), "rb") as f:
            return b"".join(f.readline() for _ in range(lines))
    with open(os.path.join(raw, "survey.json"), "rb") as f:
        put("fuzz_raw", "survey", b"\0" + f.read())
    put("fuzz_raw", "navigation", b"\1" + head("navigation/estimated.csv", 40))
    put("fuzz_raw", "frames", b"\2" + head("camera/frames.csv", 20))
    with open(os.path.join(raw, "loop_events.json"), "rb") as f:
        put("fuzz_raw", "events", b"\3" + f.read())
    with open(os.path.join(raw, "laser", "lines.bin"), "rb") as f:
        hdr = f.read(16)
        n = struct.unpack("<I", hdr[8:12])[0]
        put("fuzz_raw", "laser", b"\4" + hdr + f.read(3 * (8 + 5 * n)))
