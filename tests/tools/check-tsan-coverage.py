#!/usr/bin/env python3
"""Checks that the tsan preset instruments every core source that runs work on several threads.

ThreadSanitizer orders two accesses only through synchronisation it sees. TBB's parallel_for,
task_group and task_arena are header templates: their hand-over (the wait_context's release on
the worker, the acquire on the waiting thread, the task_group_context on the caller's stack) is
compiled into the source that calls them. When that source is not instrumented, TSan sees the
worker's accesses in instrumented code (our callbacks, libtbb) but not the release after them, and
reports races that are not there: on TBB's own context, or on data the caller frees after the
wait (the SearchMeter of FeatureCache.ProgressComesFromInsidePcls... in the CI runs of 4a99185,
abf693a and 6c794a8, whose parallel_for sat in the uninstrumented ShotKernel.cpp / FpfhKernel.cpp).

A core .cpp is threaded when it, or a core header it includes (transitively), includes TBB,
<thread>, <future> or <execution>. Every threaded source must match LOOPSCOPE_SANITIZE_ONLY_thread
in cmake/LoopscopeSanitize.cmake. Prints each one that does not; exit 1 when there is any.
"""
import os
import re
import subprocess
import sys

THREADED = re.compile(r'^\s*#\s*include\s+<(tbb/|oneapi/tbb|thread>|future>|execution>)', re.M)
QUOTED = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
INCLUDE_DIRS = ["core/src", "core/include"]


def tsan_regex():
    text = open("cmake/LoopscopeSanitize.cmake", encoding="utf-8").read()
    m = re.search(r'set\(LOOPSCOPE_SANITIZE_ONLY_thread\s+"([^"]+)"\)', text)
    if not m:
        sys.exit("check-tsan-coverage: LOOPSCOPE_SANITIZE_ONLY_thread not found in cmake/LoopscopeSanitize.cmake")
    # CMake's regex: the pattern is POSIX-extended; Python reads it the same way here.
    return re.compile(m.group(1))


def resolve(inc, including):
    for base in [os.path.dirname(including)] + INCLUDE_DIRS:
        path = os.path.normpath(os.path.join(base, inc))
        if os.path.isfile(path):
            return path
    return None


def threaded_via(path, memo, stack=()):
    """The chain of includes by which `path` reaches a threading header, or None."""
    if path in memo:
        return memo[path]
    if path in stack:
        return None
    memo[path] = None
    text = open(path, encoding="utf-8").read()
    m = THREADED.search(text)
    if m:
        memo[path] = [f"<{m.group(1).rstrip('>')}...>" if m.group(1).endswith("/") else f"<{m.group(1)}"]
        return memo[path]
    for inc in QUOTED.findall(text):
        target = resolve(inc, path)
        if target:
            chain = threaded_via(target, memo, stack + (path,))
            if chain:
                memo[path] = [target] + chain
                return memo[path]
    return None


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    os.chdir(root)
    pattern = tsan_regex()
    sources = subprocess.check_output(["git", "ls-files", "core/src/*.cpp"], text=True).split()
    memo = {}
    missing, threaded = [], 0
    for src in sources:
        chain = threaded_via(src, memo)
        if not chain:
            continue
        threaded += 1
        # loopscope_sanitize matches the absolute path; a leading "/" stands for the root's parent.
        if not pattern.search("/" + src):
            missing.append(f"{src}: threaded (via {' -> '.join(chain)}) but not instrumented by the tsan "
                           "preset; add it to LOOPSCOPE_SANITIZE_ONLY_thread in cmake/LoopscopeSanitize.cmake")
    for p in missing:
        print(p)
    if missing:
        print(f"check-tsan-coverage: {len(missing)} threaded source(s) TSan would not see")
        return 1
    print(f"check-tsan-coverage: {threaded} threaded sources of {len(sources)}, all instrumented by the tsan preset")
    return 0


if __name__ == "__main__":
    sys.exit(main())
