#!/usr/bin/env python3
"""ctest lint:clang-tidy: clang-tidy-14 with the root .clang-tidy over the project's own .cpp files.

Usage: clang_tidy.py SOURCE_DIR BUILD_DIR [JOBS=2]. The files are those of the build's
compile_commands.json under framework/ blocks/ solvers/ output/, run JOBS at a time; any warning fails the test. A file whose
preprocessed text, compile command and .clang-tidy are unchanged since it last passed is not
checked again: a stamp named by the digest of its inputs (the compile command, .clang-tidy,
clang-tidy's version and every file the compiler's depfile lists, by content) marks it passed, in
~/.cache/piezosim/clang-tidy/ (or $PIEZOSIM_LINT_CACHE), so any clone reruns only what changed.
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


def command_args(entry):
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    launcher = [i for i, a in enumerate(args[:6]) if os.path.basename(a) == "ccache"]
    return args[launcher[0] + 1:] if launcher else args


def preprocess_command(entry):
    """The compile command with -E -o - instead of -c -o OBJ (and without a ccache launcher)."""
    out, skip = [], False
    for a in command_args(entry):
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


def depfile_inputs(entry):
    """The files the compiler read for this object, from the depfile it wrote beside it
    (CMake's Makefile generator builds with -MD): None when there is none yet."""
    args = command_args(entry)
    if "-o" not in args:
        return None
    depfile = os.path.join(entry["directory"], args[args.index("-o") + 1] + ".d")
    try:
        with open(depfile) as f:
            text = f.read()
    except OSError:
        return None
    words = text.replace("\\\n", " ").split()
    return [os.path.realpath(os.path.join(entry["directory"], w)) for w in words if w != "\\" and not w.endswith(":")]


_digests = {}


def file_digest(path):
    if path not in _digests:
        with open(path, "rb") as f:
            _digests[path] = hashlib.sha256(f.read()).hexdigest()
    return _digests[path]


def stamp_of(entry, config, version, src, build):
    """A digest of everything clang-tidy's verdict on this file depends on, with the source and
    build folders' own paths taken out so that another clone of the same commit matches."""
    h = hashlib.sha256()
    command = " ".join(command_args(entry)).replace(build, "<build>").replace(src, "<src>")
    for part in (version, config, command):
        h.update(part.encode())
    inputs = depfile_inputs(entry)
    try:
        if inputs is None:
            raise OSError
        # Sorted by the normalised name: the clone's own path must not change the order.
        named = {path.replace(build, "<build>").replace(src, "<src>"): path for path in inputs}
        for name in sorted(named):
            h.update(name.encode())
            h.update(file_digest(named[name]).encode())
    except OSError:  # no depfile, or a header gone since: preprocess instead
        pre = subprocess.run(preprocess_command(entry), cwd=entry["directory"],
                             capture_output=True, check=False)
        if pre.returncode != 0:
            return None  # cannot tell: check it
        h.update(pre.stdout.replace(build.encode(), b"<build>").replace(src.encode(), b"<src>"))
    return h.hexdigest()


def stamp_folder(build):
    """Stamps live in the user's cache (like ccache's), so a fresh clone of a commit whose files
    passed before checks only what changed; PIEZOSIM_LINT_CACHE chooses another folder."""
    base = os.environ.get("PIEZOSIM_LINT_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "piezosim", "clang-tidy")
    try:
        os.makedirs(base, exist_ok=True)
        probe = os.path.join(base, ".writable")
        with open(probe, "w"):
            pass
        return base
    except OSError:
        base = os.path.join(build, "lint-clang-tidy")
        os.makedirs(base, exist_ok=True)
        return base


def check(entry, rel, src, build, stamps, config, version):
    stamp = stamp_of(entry, config, version, src, build)
    stamp_path = os.path.join(stamps, stamp) if stamp is not None else None
    if stamp_path is not None and os.path.exists(stamp_path):
        return rel, True, ""
    r = subprocess.run([TIDY, "-p", build, "--quiet", entry["file"]], cwd=src,
                       capture_output=True, text=True, check=False)
    ok = r.returncode == 0 and "warning:" not in r.stdout and "error:" not in r.stdout
    if ok and stamp_path is not None:
        with open(stamp_path, "w") as f:
            f.write(rel + "\n")
    return rel, ok, r.stdout + ("" if ok else r.stderr)


def main():
    src, build = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    with open(os.path.join(build, "compile_commands.json")) as f:
        entries = json.load(f)
    with open(os.path.join(src, ".clang-tidy")) as f:
        config = f.read()
    version = subprocess.run([TIDY, "--version"], capture_output=True, text=True).stdout
    stamps = stamp_folder(build)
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
