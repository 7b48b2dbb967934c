#!/usr/bin/python3
"""tree_copy.py - a scratch copy of the source tree and its build, for the
tests that change sources (tests/mutate.py, tests/test_check_nomalloc.sh).

  tree_copy.py DEST        copy the tree at the working directory into DEST

The source tree is copied as it is on disk (uncommitted edits included),
without .git, results/ and runs/; the build directory ($B, default build)
goes to DEST/build with its files' times, without the parts no test of a
changed source needs (fuzzing, check-targets, the fresh-machine root,
benchmarks), so that make in the copy rebuilds only what a change
touches.  Run make there with keep_version(DEST) (-o build/host/gnp_version.h): the copy has
no git history, and the version header would otherwise be rewritten and
relink everything.
"""
import os
import shutil
import sys

SKIP_TOP = {".git", "results", "runs"}
SKIP_BUILD = {"fuzz", "check-targets", "fresh-root", "bench", "behaviour", "sim-plots", "bench-mpi"}
VERSION_HEADER = "build/host/gnp_version.h"


def keep_version(dst):
    """make's option that keeps the copy's version header as it is (none
    when the build had none: then make writes one)."""
    return ["-o", VERSION_HEADER] if os.path.exists(os.path.join(dst, VERSION_HEADER)) else []


def copy_tree(src, dst, build):
    """Copy the tree at src into dst (which must exist) and src/build into dst/build."""
    for name in os.listdir(src):
        if name in SKIP_TOP or name.startswith("build") or name == build:
            continue
        s, d = os.path.join(src, name), os.path.join(dst, name)
        if os.path.isdir(s) and not os.path.islink(s):
            shutil.copytree(s, d, symlinks=True)
        else:
            shutil.copy2(s, d, follow_symlinks=False)
    os.makedirs(os.path.join(dst, "build"), exist_ok=True)
    built = os.path.join(src, build)
    if os.path.isdir(built):
        for name in os.listdir(built):
            if name in SKIP_BUILD:
                continue
            s, d = os.path.join(built, name), os.path.join(dst, "build", name)
            if os.path.isdir(s) and not os.path.islink(s):
                shutil.copytree(s, d, symlinks=True)
            else:
                shutil.copy2(s, d, follow_symlinks=False)


if __name__ == "__main__":
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print("usage: tree_copy.py DEST (an existing directory)", file=sys.stderr)
        sys.exit(2)
    copy_tree(os.getcwd(), sys.argv[1], os.environ.get("B", "build"))
