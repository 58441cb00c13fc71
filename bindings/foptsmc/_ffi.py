"""Loading of the compiled library through cffi (ABI mode).

The shared library ``libfoptsmc.so`` and the public header ``include/foptsmc.h`` are
installed inside this package by CMake (scikit-build-core) and found with
:mod:`importlib.resources`.  The C declarations are read from the header's ``cffi``
section, so they are written once, in C.
"""
from __future__ import annotations

import importlib.resources
import re

import cffi

ffi = cffi.FFI()


def _cdef_from_header(text: str) -> str:
    match = re.search(r"/\* --- cffi-begin --- \*/(.*)/\* --- cffi-end --- \*/", text, re.S)
    if match is None:
        raise RuntimeError("foptsmc.h has no cffi section")
    return match.group(1)


def _editable_rebuild() -> None:
    """Import the module CMake installs beside the library: in an editable install with
    ``editable.rebuild`` (pyproject.toml) scikit-build-core rebuilds the C library when such
    a module is imported and its sources changed.  Elsewhere it is an ordinary import."""
    try:
        from . import _build  # noqa: F401
    except ImportError:  # a source tree without a CMake install
        pass


def _load():
    _editable_rebuild()
    pkg = importlib.resources.files("foptsmc")
    header = pkg / "include" / "foptsmc.h"
    library = pkg / "libfoptsmc.so"
    if not library.is_file():
        raise ImportError(
            f"compiled library not found at {library}: install foptsmc with "
            "'pip install .' so that CMake builds it")
    ffi.cdef(_cdef_from_header(header.read_text()))
    return ffi.dlopen(str(library))


lib = _load()
NULL = ffi.NULL


def as_ptr(array):
    """double* into a C-contiguous float64 numpy array (no copy)."""
    return ffi.cast("double *", array.ctypes.data)
