"""piezosim post-processing: read run files, plot them, report on them.

    import piezosim
    run = piezosim.open("quickstart.h5")
    y = run["stage.y"]            # a Signal: y.t (s), y.values, y.unit, y.data [rows x width]
    run.metrics["err.rms_error"]  # a float with .unit
    run.scenario_text, run.scenario.connections, run.solver["steps"], run.status
    run.runs                      # a sweep file: one Run per /runs/<index>, with .params

    python3 -m piezosim.plot RUN.h5 [--signals ...] [-o DIR]   # PNG figures
    python3 -m piezosim.report RUN.h5                          # metrics table + HTML report

Needs h5py, numpy and (for plots) matplotlib; pandas and xarray only for their helpers.
The file layout is described in docs/postprocessing.md.
"""

from .run import Metric, Run, Signal, SweepTable, h5open, open  # noqa: A004
from .scenario import Scenario

__version__ = "0.1.0"

__all__ = ["open", "Run", "Signal", "Metric", "SweepTable", "Scenario", "h5open", "dataframe"]


def dataframe(obj, signals=None):
    """A pandas DataFrame of a Run (its signals, or the named ones), a Signal, or a SweepTable.
    pandas is imported only here; without it this raises ImportError saying how to install it."""
    if isinstance(obj, Signal):
        return obj.dataframe()
    if isinstance(obj, SweepTable):
        return obj.dataframe()
    if isinstance(obj, Run):
        return obj.dataframe(signals)
    return open(obj).dataframe(signals)
