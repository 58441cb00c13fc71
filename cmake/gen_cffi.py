"""Build step: write the out-of-line cffi ABI module from foptsmc.h.

    python gen_cffi.py <foptsmc.h> <out/_fop_cffi.py>

The module holds the parsed declarations (``ffi = _cffi_backend.FFI(...)``), so that
``import foptsmc`` does not parse the header at import time (docs/packaging.md has the
measured difference).  It stays ABI mode (``ffi.dlopen``): no CPython API, one py3 wheel.
"""
from __future__ import annotations

import importlib.util
import pathlib
import sys

import cffi


def main(header: str, out: str) -> int:
    here = pathlib.Path(__file__).resolve().parent
    spec = importlib.util.spec_from_file_location(
        "_cdef", here.parent / "bindings" / "foptsmc" / "_cdef.py")
    cdef = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cdef)
    builder = cffi.FFI()
    builder.cdef(cdef.from_header(pathlib.Path(header).read_text()))
    builder.set_source("foptsmc._fop_cffi", None)
    target = pathlib.Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_suffix(".tmp")
    builder.emit_python_code(str(tmp))
    tmp.replace(target)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: gen_cffi.py <foptsmc.h> <out/_fop_cffi.py>")
    sys.exit(main(sys.argv[1], sys.argv[2]))
