#!/usr/bin/python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/ (run from anywhere; rerun after adding
scenarios or error tests). Seeds are named by their content's hash, so a rerun adds, never
duplicates.

  scenario:  every scenarios/**/*.toml, and the malformed scenarios of
             tests/framework/scenario_errors_test.cpp (its valid PidLoop text with each
             replace(kValid, "from", "to") applied).
  from_file: the CSV tables of tests/ (byte 0 = mode, see from_file_fuzzer.cpp) and small HDF5
             files written with h5py (a run file's signal with its time axis; /d with /t).
  overrides: --set lines and [sweep] bodies from the docs and the tests.
"""
import glob
import hashlib
import io
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def put(target, data):
    if isinstance(data, str):
        data = data.encode()
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    name = hashlib.sha1(data).hexdigest()[:16]
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def c_unescape(s):
    return bytes(s, "utf-8").decode("unicode_escape").encode("latin-1").decode("utf-8")


def pid_loop(solver='method = "erk"', log='signals = ["stage.y"]'):
    """tests/support/pid_loop_fixture.hpp's PidLoop{.solver, .log}.text()."""
    def lines(t):
        return t if not t or t.endswith("\n") else t + "\n"
    s = "[simulation]\nt_end = 0.01\n"
    if solver:
        s += "\n[solver]\n" + lines(solver)
    s += '\n[[block]]\nname = "ref"\ntype = "trajectory.sine"\n' + lines("amplitude = 1e-6\nfrequency = 50.0")
    s += '\n[[block]]\nname = "pid"\ntype = "control.pid"\nperiod = 50e-6\n' + lines("kp = 1.0")
    s += '\n[[block]]\nname = "stage"\ntype = "plant.second_order"\n' + lines("wn = 2700.0\nzeta = 0.3")
    s += '\n[connections]\npid.r = "ref.y"\npid.y = "stage.y"\nstage.u = "pid.u"\n'
    if log:
        s += "\n[log]\n" + lines(log)
    return s


STR = r'"((?:[^"\\]|\\.)*)"'


def scenario_seeds():
    for path in glob.glob(os.path.join(ROOT, "scenarios", "**", "*.toml"), recursive=True):
        with open(path, "rb") as f:
            put("scenario", f.read())
    valid = pid_loop()
    put("scenario", valid)
    with open(os.path.join(ROOT, "tests", "framework", "scenario_errors_test.cpp")) as f:
        src = f.read()
    for a, b in re.findall(r"replace\(kValid,\s*" + STR + r",\s*" + STR + r"\)", src):
        a, b = c_unescape(a), c_unescape(b)
        if a in valid:
            put("scenario", valid.replace(a, b, 1))


def from_file_seeds():
    csvs = ["t, y\n0.0, 0.0\n0.01, 1.0\n0.02, 0.5\n",
            "# comment\ntime,x,y\n\n0,1,2\n0.005,3,4\n0.01,5,6\n0.015,7,8\n",
            "t,y\n-0.01,1\n0,2\n1e-3,3\n",
            "t,y\n0,1\n0,2\n", "t,y\n0,nan\n", "t,y\n", "", "1,2\n3,4\n", "t,y\n0,1,2\n"]
    for p in glob.glob(os.path.join(ROOT, "tests", "**", "*.csv"), recursive=True):
        with open(p) as f:
            csvs.append(f.read())
    for i, c in enumerate(csvs):
        put("from_file", bytes([i % 2]) + c.encode())
    try:
        import h5py
        import numpy as np
    except ImportError:
        print("h5py missing: no HDF5 seeds", file=sys.stderr)
        return
    def h5(build):
        bio = io.BytesIO()
        with h5py.File(bio, "w") as f:
            build(f)
        return bio.getvalue()
    def run_file(f, n=5, cols=None):
        t = f.create_dataset("/time/log", data=np.arange(n) * 1e-3)
        t.make_scale("t")
        shape = (n,) if cols is None else (n, cols)
        y = f.create_dataset("/signals/src/y", data=np.arange(np.prod(shape), dtype="f8").reshape(shape))
        y.dims[0].attach_scale(t)
    def plain(f, n=4):
        f["/d"] = np.linspace(0, 1, n)
        f["/t"] = np.arange(n) * 2e-3
    put("from_file", bytes([2]) + h5(run_file))
    put("from_file", bytes([2]) + h5(lambda f: run_file(f, 3, 2)))
    put("from_file", bytes([3]) + h5(plain))
    put("from_file", bytes([3]) + h5(lambda f: (f.create_dataset("/d", data=np.int32([1, 2])),
                                              f.create_dataset("/t", data=[0.0, 0.0]))))


def overrides_seeds():
    sets = ["pid.kp=3e5", "pid.ki=1e9\nstage.wn=3000.0", "simulation.t_end=0.02",
            "solver.rtol=1e-6", "log.file=\"x.h5\"", "adc.period=\"1/20000\"",
            "adc.range=[0.0, 1e-5]", "solver.method=\"ark\"", "pid.kp=", "=1", "pid.kp=\"x\"",
            "nosuch.kp=1", "pid.nosuch=1", "log.period=1e-4", "simulation.t_end=-1"]
    for s in sets:
        put("overrides", b"\x00" + s.encode())
    sweeps = ['"pid.kp" = { linspace = [1e5, 3e5, 3] }',
              'mode = "zip"\n"pid.kp" = [1e5, 2e5]\n"pid.ki" = [1e8, 2e8]',
              'mode = "monte_carlo"\nruns = 3\nseed = 7\n"stage.wn" = { normal = [2700, 50] }',
              '"pid.kp" = { logspace = [1e4, 1e6, 3] }\n"stage.zeta" = [0.2, 0.3]',
              'mode = "monte_carlo"\nruns = 2\n"stage.wn" = { uniform = [2000, 3000] }',
              '"adc.period" = ["1/20000", "1/10000"]', '"simulation.t_end" = [0.01, 0.02]']
    for p in glob.glob(os.path.join(ROOT, "scenarios", "*.toml")):
        with open(p) as f:
            text = f.read()
        m = re.search(r"^\[sweep\]\n(.*?)(?=^\[|\Z)", text, re.S | re.M)
        if m:
            sweeps.append(m.group(1))
    for s in sweeps:
        put("overrides", b"\x01" + s.encode())


if __name__ == "__main__":
    scenario_seeds()
    from_file_seeds()
    overrides_seeds()
    for t in ("scenario", "from_file", "overrides"):
        print(t, len(os.listdir(os.path.join(HERE, "corpus", t))))
