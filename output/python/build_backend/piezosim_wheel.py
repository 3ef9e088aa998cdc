"""A PEP 517 build backend for the piezosim post-processing package, with no dependencies.

pip builds a wheel in an isolated environment and installs the backend's requirements there from
an index; on a machine without network access a setuptools backend cannot be fetched. This one
is in the source tree (pyproject.toml's backend-path) and needs only the standard library: it
reads [project] from pyproject.toml and zips the `piezosim` package into a pure-Python wheel
(PEP 427) with its metadata (core metadata 2.1) and console scripts (entry_points.txt).
"""
import base64
import hashlib
import os
import tomllib
import zipfile

_HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _project():
    with open(os.path.join(_HERE, "pyproject.toml"), "rb") as f:
        return tomllib.load(f)["project"]


def _dist_info(p):
    return f"{p['name']}-{p['version']}.dist-info"


def _metadata(p):
    lines = ["Metadata-Version: 2.1", f"Name: {p['name']}", f"Version: {p['version']}",
             f"Summary: {p['description']}", f"Requires-Python: {p['requires-python']}"]
    lines += [f"Requires-Dist: {d}" for d in p.get("dependencies", [])]
    for extra, deps in p.get("optional-dependencies", {}).items():
        lines.append(f"Provides-Extra: {extra}")
        lines += [f'Requires-Dist: {d}; extra == "{extra}"' for d in deps]
    return "\n".join(lines) + "\n"


def _entry_points(p):
    scripts = p.get("scripts", {})
    return "[console_scripts]\n" + "".join(f"{k} = {v}\n" for k, v in scripts.items())


_WHEEL = "Wheel-Version: 1.0\nGenerator: piezosim_wheel\nRoot-Is-Purelib: true\nTag: py3-none-any\n"


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    p = _project()
    d = os.path.join(metadata_directory, _dist_info(p))
    os.makedirs(d, exist_ok=True)
    for name, text in (("METADATA", _metadata(p)), ("WHEEL", _WHEEL),
                       ("entry_points.txt", _entry_points(p))):
        with open(os.path.join(d, name), "w", encoding="utf-8") as f:
            f.write(text)
    return _dist_info(p)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    p = _project()
    wheel_name = f"{p['name']}-{p['version']}-py3-none-any.whl"
    files = []
    package = os.path.join(_HERE, "piezosim")
    for root, dirs, names in os.walk(package):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for n in sorted(names):
            if n.endswith(".py"):
                path = os.path.join(root, n)
                with open(path, "rb") as f:
                    files.append((os.path.relpath(path, _HERE).replace(os.sep, "/"), f.read()))
    info = _dist_info(p)
    files += [(f"{info}/METADATA", _metadata(p).encode()), (f"{info}/WHEEL", _WHEEL.encode()),
              (f"{info}/entry_points.txt", _entry_points(p).encode())]
    record = [_record_line(n, data) for n, data in files] + [f"{info}/RECORD,,"]
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel_name), "w",
                         zipfile.ZIP_DEFLATED) as z:
        for n, data in files:
            z.writestr(n, data)
        z.writestr(f"{info}/RECORD", "\n".join(record) + "\n")
    return wheel_name
