"""The scenario stored in a run file (/scenario), parsed with tomllib.

Only what post-processing needs: the blocks with their types and parameters, the connections
(input -> the output that drives it), the logged signals and the [sweep] table.
"""

from __future__ import annotations

import tomllib

# keys of a [sweep] parameter's value table, so that `pid.kp = {linspace = [...]}` (a dotted,
# unquoted key) and `"pid.kp" = {linspace = [...]}` are both read as the parameter "pid.kp"
_SWEEP_VALUE_KEYS = {"linspace", "logspace", "normal", "uniform", "values", "list"}
_SWEEP_OPTIONS = {"mode", "runs", "seed", "output", "files", "threads", "jobs", "summary"}


def _flatten(table, leaf_is_dict=lambda d: False, prefix=""):
    """{'pid': {'r': 'ref.y'}} -> {'pid.r': 'ref.y'} (dotted TOML keys become nested tables)."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and not leaf_is_dict(value):
            out.update(_flatten(value, leaf_is_dict, name + "."))
        else:
            out[name] = value
    return out


class Scenario:
    """A parsed scenario.

    blocks:      {name: parameter table (a dict, including 'type')}
    types:       {name: type}, e.g. {'pid': 'control.pid'}
    connections: {'blk.port' (an input): 'src.port' (the output that drives it)}
    log:         the [log] table;  sweep: the [sweep] parameters {name: spec}, sweep_options
    """

    def __init__(self, text: str):
        self.text = text
        self.data = tomllib.loads(text)
        blocks = self.data.get("block", [])
        self.blocks = {b["name"]: b for b in blocks if isinstance(b, dict) and "name" in b}
        self.types = {n: b.get("type", "") for n, b in self.blocks.items()}
        self.connections = {k: v for k, v in _flatten(self.data.get("connections", {})).items()
                            if isinstance(v, str)}
        self.log = self.data.get("log", {})
        sweep = self.data.get("sweep", {})
        self.sweep_options = {k: v for k, v in sweep.items() if k in _SWEEP_OPTIONS}
        params = {k: v for k, v in sweep.items() if k not in _SWEEP_OPTIONS}
        self.sweep = _flatten(params, lambda d: bool(set(d) & _SWEEP_VALUE_KEYS))

    def driver(self, block: str, port: str):
        """The output ('src.port') that drives input block.port, or None."""
        return self.connections.get(f"{block}.{port}")

    def of_family(self, family: str):
        """Names of the blocks whose type is '<family>.*', in scenario order."""
        return [n for n, t in self.types.items() if t.split(".", 1)[0] == family]

    def of_type(self, type_name: str):
        return [n for n, t in self.types.items() if t == type_name]

    def param(self, block: str, name: str, default=None):
        return self.blocks.get(block, {}).get(name, default)

    def __repr__(self):
        return f"Scenario({len(self.blocks)} blocks, {len(self.connections)} connections)"


def parse(text: str | None):
    """A Scenario, or None when there is no text or it does not parse."""
    if not text:
        return None
    try:
        return Scenario(text)
    except (tomllib.TOMLDecodeError, TypeError, KeyError, AttributeError):
        return None
