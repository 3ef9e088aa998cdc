"""The run file and the sweep file in the netCDF world (issue 16): `ncdump -h` reads them and names
every signal; xarray opens every block group with both engines (netcdf4, h5netcdf) and returns
the signals with their time coordinate equal to what h5py reads through the attached dimension
scale; the CF attributes are there; a killed run's file opens once `h5clear -s` has cleared it.

A test skips (visibly, unittest's skip) only where a tool is missing: ncdump (netcdf-bin),
h5clear (hdf5-tools), netCDF4 (python3-netcdf4), h5netcdf (python3-h5netcdf), xarray."""

import os
import shutil
import signal
import subprocess
import time

import numpy as np

import pzutil
from pzutil import CLI, QUICKSTART, TempDirTest, need_cli, run_cli

import h5py

try:
    import xarray as xr
except ImportError:       # the tests that need it skip
    xr = None

ENGINES = ("netcdf4", "h5netcdf")

# The quickstart without a [log] period: each signal on its own rate's axis (stage.y on
# `continuous`, pid.u and adc.y on `discrete_5e-05`), and a width-2 signal (a mux).
MULTI_RATE_EXTRA = """
[[block]]
name = "both"
type = "math.mux"
"""


def multi_rate_text():
    with open(QUICKSTART, encoding="utf-8") as f:
        text = f.read()
    text = text.replace("t_end = 0.2 ", "t_end = 0.01").replace("t_from = 0.1 ", "t_from = 0.0")
    head, log = text.split("[log]")
    head = head.replace("[connections]", MULTI_RATE_EXTRA + "\n[connections]")
    head = head.replace('err.y   = "stage.y"',
                        'err.y   = "stage.y"\nboth.u1 = "stage.y"\nboth.u2 = "pid.u"')
    return head + ('[log]\nfile = "multi.h5"\n'
                   'signals = ["ref.y", "stage.y", "pid.u", "adc.y", "both.y"]\n')


def need_engine(test, engine):
    if xr is None:
        test.skipTest("no xarray (python3-xarray)")
    module = "netCDF4" if engine == "netcdf4" else "h5netcdf"
    try:
        __import__(module)
    except ImportError:
        test.skipTest(f"no {module} (python3-{module.lower()})")


def need_tool(test, tool):
    if shutil.which(tool) is None:
        test.skipTest(f"no {tool} on PATH")


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def signals_of(path):
    """{'/signals/<block>/<port>': (time values, data, time axis name)} as h5py reads them."""
    out = {}
    with h5py.File(path, "r") as f:
        for block, g in f["signals"].items():
            if not isinstance(g, h5py.Group):
                continue
            for port, ds in g.items():
                if h5py.h5ds.is_scale(ds.id):
                    continue
                scale = ds.dims[0][0]
                out[f"/signals/{block}/{port}"] = (scale[()], ds[()],
                                                   scale.name.rsplit("/", 1)[-1])
    return out


class NetcdfCase(TempDirTest):
    def run_files(self):
        """(quickstart file, multi-rate file), written by the CLI."""
        need_cli(self)
        quick = self.path("quickstart.h5")
        with open(QUICKSTART, encoding="utf-8") as f:
            short = f.read().replace("t_end = 0.2 ", "t_end = 0.02").replace("t_from = 0.1 ",
                                                                            "t_from = 0.01")
        run_cli(self, self.path("quickstart.toml"), quick, text=short)
        multi = self.path("multi.h5")
        run_cli(self, self.path("multi.toml"), multi, text=multi_rate_text())
        return quick, multi

    def check_xarray(self, path, expected_axes=None):
        """Every block group opens with both engines; each signal's dims are (axis, width_<n>)
        and its time coordinate equals h5py's."""
        signals = signals_of(path)
        self.assertGreater(len(signals), 0)
        axes = {axis for _t, _d, axis in signals.values()}
        if expected_axes is not None:
            self.assertEqual(axes, expected_axes)
        for engine in ENGINES:
            need_engine(self, engine)
            for where, (t, data, axis) in signals.items():
                block, port = where.split("/")[2:]
                with xr.open_dataset(path, group=f"signals/{block}", engine=engine) as ds:
                    self.assertIn(port, ds.data_vars, f"{engine}: {where}")
                    da = ds[port]
                    self.assertEqual(da.dims, (axis, f"width_{data.shape[1]}"),
                                     f"{engine}: {where}")
                    self.assertIn(axis, da.coords, f"{engine}: {where} has no time coordinate")
                    np.testing.assert_array_equal(da.coords[axis].values, t)
                    np.testing.assert_array_equal(da.values, data)
                    self.assertEqual(ds[axis].attrs["units"], "s")
                    self.assertEqual(ds[axis].attrs["axis"], "T")
                    self.assertIn(f"{block}.{port}", da.attrs["long_name"])
                    self.assertIn("units", da.attrs)


class RunFile(NetcdfCase):
    def test_ncdump_names_every_signal(self):
        need_tool(self, "ncdump")
        for path in self.run_files():
            p = subprocess.run(["ncdump", "-h", path], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            for where, (_t, data, axis) in signals_of(path).items():
                port = where.rsplit("/", 1)[-1]
                self.assertIn(f"double {port}({axis}, width_{data.shape[1]}) ;", p.stdout,
                              f"{os.path.basename(path)}: {where}")
            self.assertIn(':Conventions = "CF-1.10" ;', p.stdout)
            for group in ("meta", "metrics", "signals", "time"):
                self.assertIn(f"group: {group} {{", p.stdout)

    def test_xarray_reads_the_signals_with_their_time(self):
        quick, multi = self.run_files()
        self.check_xarray(quick, {"log"})
        self.check_xarray(multi, {"continuous", "discrete_5e-05"})

    def test_cf_attributes(self):
        quick, _ = self.run_files()
        with h5py.File(quick, "r") as f:
            self.assertEqual(text(f.attrs["Conventions"]), "CF-1.10")
            t = f["time/log"]
            self.assertEqual(text(t.attrs["units"]), "s")
            self.assertEqual(text(t.attrs["axis"]), "T")
            y = f["signals/stage/y"]
            self.assertEqual(text(y.attrs["units"]), "m")
            self.assertEqual(text(y.attrs["long_name"]), "stage.y (plant.second_order)")
            self.assertEqual(y.dims[0][0].name, "/time/log")   # h5py readers keep working
            self.assertNotIn("unit", y.attrs)                    # one name only
            self.assertEqual(text(f["metrics/err/rms_error"].attrs["units"]), "m")

    def test_a_killed_run_opens_after_h5clear(self):
        need_cli(self)
        need_tool(self, "h5clear")
        need_engine(self, "netcdf4")
        out = self.path("killed.h5")
        proc = subprocess.Popen([CLI, "run", QUICKSTART, "-o", out, "--quiet", "--set",
                                 "simulation.t_end=1000"], cwd=self.tmp,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 20.0
            rows = 0
            while rows < 5000 and time.monotonic() < deadline:    # past a flush or two
                time.sleep(0.2)
                try:
                    with h5py.File(out, "r", swmr=True) as f:
                        rows = f["time/log"].shape[0]
                except (OSError, KeyError):
                    rows = 0
        finally:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
        self.assertGreater(rows, 0, "the run wrote no rows in 20 s")
        p = subprocess.run(["h5clear", "-s", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out, "r") as f:
            self.assertEqual(text(f["meta"].attrs["status"]), "running")
        self.check_xarray(out, {"log"})


class SweepFile(NetcdfCase):
    def sweep(self):
        need_cli(self)
        with open(QUICKSTART, encoding="utf-8") as f:
            scenario = f.read().replace("t_end = 0.2 ", "t_end = 0.01").replace(
                "t_from = 0.1 ", "t_from = 0.0")
        scenario += '\n[sweep]\nmode = "grid"\n"pid.kp" = [1e5, 2e5]\n'
        path = self.path("sweep.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(scenario)
        out = self.path("sweep.h5")
        p = subprocess.run([CLI, "sweep", path, "-o", out, "--quiet", "--threads", "1"],
                           capture_output=True, text=True, cwd=self.tmp)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return out

    def test_ncdump_reads_the_sweep_file(self):
        need_tool(self, "ncdump")
        out = self.sweep()
        p = subprocess.run(["ncdump", "-h", out], capture_output=True, text=True, cwd=self.tmp)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(':Conventions = "CF-1.10" ;', p.stdout)
        with h5py.File(out, "r") as f:
            columns = [text(c) for c in f["summary"].attrs["columns"]]
        for c in columns:
            self.assertIn(f"{c}(index) ;", p.stdout, c)

    def test_xarray_reads_the_summary_and_the_runs(self):
        out = self.sweep()
        with h5py.File(out, "r") as f:
            columns = {text(c) for c in f["summary"].attrs["columns"]}
            index = f["summary/index"][()]
            kp = f["summary/pid.kp"][()]
            runs = sorted(f["runs"])
        for engine in ENGINES:
            need_engine(self, engine)
            with xr.open_dataset(out, group="summary", engine=engine) as ds:
                self.assertEqual(set(ds.variables), columns)
                np.testing.assert_array_equal(ds["index"].values, index)
                np.testing.assert_array_equal(ds["pid.kp"].values, kp)
                self.assertEqual(ds["pid.kp"].dims, ("index",))
        self.assertEqual(len(runs), 2)
        for i in runs:      # each run file opens the same way as a run of `piezosim run`
            self.check_xarray(os.path.join(self.tmp, "sweep.runs", f"{i}.h5"), {"log"})


if __name__ == "__main__":
    pzutil.main()
