#!/usr/bin/env python3
"""ctest lint:clang-tidy: clang-tidy-14 with the root .clang-tidy over the project's own .cpp files.

Usage: clang_tidy.py SOURCE_DIR BUILD_DIR [JOBS=2]. The files are those of the build's
compile_commands.json under framework/ blocks/ solvers/ output/, run JOBS at a time; any warning fails the test. A file whose
preprocessed text, compile command and .clang-tidy are unchanged since it last passed is not
checked again (a stamp per file in BUILD_DIR/lint-clang-tidy/), so a rerun checks only what changed.
"""
import concurrent.futures
import hashlib
import json
import os
import shlex
import subprocess
import sys

TIDY = "clang-tidy-14"
# The library, the blocks and the CLI; tests are formatted (lint:clang-format) but not tidied:
# a cold tidy of all ~190 files would take most of CI's time on two cores.
OWN = ("framework/", "blocks/", "solvers/", "output/")
NOT_OWN = ("tests/benchmarks/peers/",)


def preprocess_command(entry):
    """The compile command with -E -o - instead of -c -o OBJ (and without a ccache launcher)."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    if os.path.basename(args[0]) == "ccache":
        args = args[1:]
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    return out + ["-E", "-P", "-o", "-"]


def stamp_of(entry, config, version):
    pre = subprocess.run(preprocess_command(entry), cwd=entry["directory"],
                         capture_output=True, check=False)
    if pre.returncode != 0:
        return None  # cannot tell: check it
    h = hashlib.sha256()
    for part in (version, config, entry.get("command", ""), " ".join(entry.get("arguments", []))):
        h.update(part.encode())
    h.update(pre.stdout)
    return h.hexdigest()


def check(entry, rel, src, build, stamps, config, version):
    stamp_path = os.path.join(stamps, rel.replace("/", "__") + ".stamp")
    stamp = stamp_of(entry, config, version)
    if stamp is not None and os.path.exists(stamp_path):
        with open(stamp_path) as f:
            if f.read() == stamp:
                return rel, True, ""
    r = subprocess.run([TIDY, "-p", build, "--quiet", entry["file"]], cwd=src,
                       capture_output=True, text=True, check=False)
    ok = r.returncode == 0 and "warning:" not in r.stdout and "error:" not in r.stdout
    if ok and stamp is not None:
        with open(stamp_path, "w") as f:
            f.write(stamp)
    elif os.path.exists(stamp_path):
        os.remove(stamp_path)
    return rel, ok, r.stdout + ("" if ok else r.stderr)


def main():
    src, build = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    with open(os.path.join(build, "compile_commands.json")) as f:
        entries = json.load(f)
    with open(os.path.join(src, ".clang-tidy")) as f:
        config = f.read()
    version = subprocess.run([TIDY, "--version"], capture_output=True, text=True).stdout
    stamps = os.path.join(build, "lint-clang-tidy")
    os.makedirs(stamps, exist_ok=True)
    own = {}
    for e in entries:
        rel = os.path.relpath(os.path.realpath(os.path.join(e["directory"], e["file"])), src)
        if rel.startswith(OWN) and not rel.startswith(NOT_OWN) and rel.endswith(".cpp"):
            own[rel] = e
    failed = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(check, e, rel, src, build, stamps, config, version)
                   for rel, e in sorted(own.items())]
        for fut in concurrent.futures.as_completed(futures):
            rel, ok, text = fut.result()
            if not ok:
                failed.append(rel)
                sys.stdout.write(text)
    print(f"clang-tidy: {len(own)} files, {len(failed)} with warnings")
    for rel in sorted(failed):
        print("  " + rel)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
