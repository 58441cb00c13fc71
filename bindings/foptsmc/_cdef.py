"""The C declarations cffi needs, read from the header's ``cffi`` section (plain C between
the ``cffi-begin`` / ``cffi-end`` markers of ``foptsmc.h``), so that they are written once.

Used at build time by ``cmake/gen_cffi.py`` (the out-of-line ABI module
``foptsmc/_fop_cffi.py``) and, where that module is missing (a source tree), at import
time by :mod:`foptsmc._ffi`.  No dependency: the build script loads this file by path.
"""
from __future__ import annotations

import re

_SECTION = re.compile(r"/\* --- cffi-begin --- \*/(.*)/\* --- cffi-end --- \*/", re.S)
#: The export macro of foptsmc.h (visibility / dllexport): not C that cffi parses.
_EXPORT = re.compile(r"\bFOP_API\s+")


def from_header(text: str) -> str:
    """The cffi section of ``text`` (foptsmc.h) with the export macro removed."""
    match = _SECTION.search(text)
    if match is None:
        raise RuntimeError("foptsmc.h has no cffi section")
    return _EXPORT.sub("", match.group(1))
