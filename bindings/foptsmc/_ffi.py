"""Loading of the compiled library through cffi (ABI mode).

The shared library ``libfoptsmc.so`` and the public header ``include/foptsmc.h`` are
installed inside this package by CMake (scikit-build-core) and found with
:mod:`importlib.resources`.  The C declarations are written once, in the header's ``cffi``
section; the build turns them into the out-of-line ABI module ``_fop_cffi`` (already
parsed: ``import foptsmc`` does not run cffi's C parser).  Without that module (a tree
that CMake did not install into) the header is parsed here, in-line.
"""
from __future__ import annotations

import importlib.resources


def _ffi():
    try:
        from ._fop_cffi import ffi as out_of_line
        return out_of_line, False
    except ImportError:
        import cffi
        return cffi.FFI(), True


ffi, _INLINE = _ffi()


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
    if _INLINE:
        from ._cdef import from_header
        ffi.cdef(from_header(header.read_text()))
    return ffi.dlopen(str(library))


lib = _load()
NULL = ffi.NULL


def as_ptr(array):
    """double* into a C-contiguous float64 numpy array (no copy)."""
    return ffi.cast("double *", array.ctypes.data)


def load_function(path, name: str, ctype: str):
    """(handle, fn): the C function ``name`` of the shared library at ``path`` as cdata of
    the function-pointer type ``ctype`` of this ffi (e.g. a generated robot's
    ``fop_robot_desc_<name>``); keep ``handle`` alive as long as ``fn`` is used.  Works with
    the out-of-line module, which another FFI cannot include."""
    import ctypes

    handle = ctypes.CDLL(str(path))
    address = ctypes.cast(getattr(handle, name), ctypes.c_void_p).value
    return handle, ffi.cast(ctype, address)
