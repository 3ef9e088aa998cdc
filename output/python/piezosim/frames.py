"""pandas and xarray helpers. Both libraries are optional and imported only when used."""

from __future__ import annotations

import numpy as np


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            "piezosim's DataFrame helpers need pandas, which is not installed for this Python. "
            "On Debian: apt-get install python3-pandas (there is no pip registry here). "
            "Everything else in piezosim works without it.") from e
    return pandas


def _xarray():
    try:
        import xarray
    except ImportError as e:
        raise ImportError(
            "piezosim's to_xarray() needs xarray, which is not installed for this Python. "
            "On Debian: apt-get install python3-xarray.") from e
    return xarray


def _columns(sig):
    if sig.width == 1:
        return [sig.name]
    return [f"{sig.name}[{k}]" for k in range(sig.width)]


def signal_frame(sig):
    """One signal as a DataFrame: index 'time' (s), one column per component."""
    pd = _pandas()
    df = pd.DataFrame(sig.data, index=pd.Index(sig.t, name="time"), columns=_columns(sig))
    df.attrs["units"] = {c: sig.unit for c in df.columns}
    return df


def run_frame(run, signals=None):
    """Several signals as one DataFrame indexed by time.

    Signals on one time axis share its index; signals on different axes are outer-joined on the
    union of their times (NaN where a signal was not sampled: use .ffill() for held signals)."""
    pd = _pandas()
    names = list(run.signals) if signals is None else list(signals)
    frames = [signal_frame(run.signal(n)) for n in names]
    if not frames:
        return pd.DataFrame()
    axes = {run.signal(n).axis_path for n in names}
    if len(axes) == 1:
        df = pd.concat(frames, axis=1)
    else:                                   # aligning needs unique times: keep the last row
        frames = [f[~f.index.duplicated(keep="last")] for f in frames]
        df = pd.concat(frames, axis=1, join="outer").sort_index()
    df.index.name = "time"
    df.attrs["units"] = {c: u for f in frames for c, u in f.attrs["units"].items()}
    return df


def signal_xarray(sig):
    xr = _xarray()
    dims = ["time"] if sig.width == 1 else ["time", "component"]
    values = sig.values
    return xr.DataArray(np.asarray(values), coords={"time": sig.t}, dims=dims, name=sig.name,
                        attrs={"units": sig.unit, "block_type": sig.block_type,
                               "sample_period": sig.sample_period})
