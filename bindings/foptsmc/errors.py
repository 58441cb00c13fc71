"""Exceptions raised for errors reported by the C library or found in Python."""
from __future__ import annotations

from ._ffi import ffi, lib


class FoptsmcError(RuntimeError):
    """An operation failed; ``status`` is the C status code (fop_status), if any."""

    def __init__(self, message: str, status: int | None = None):
        super().__init__(message)
        self.status = status


class InvalidInputError(FoptsmcError, ValueError):
    """Bad input: NaN/Inf, wrong shape, parameter out of range, bad time step."""


_INPUT_STATUSES = {lib.FOP_ERR_NULL, lib.FOP_ERR_NONFINITE, lib.FOP_ERR_PARAM, lib.FOP_ERR_DT,
                   lib.FOP_ERR_SIZE, lib.FOP_ERR_CONFIG}


def raise_for_status(status: int, message) -> None:
    """Raise the matching exception for a non-zero fop_status; ``message`` is a C string
    (cdata) or Python str with the detail."""
    if status == lib.FOP_OK:
        return
    if not isinstance(message, str):
        message = ffi.string(message).decode() if message != ffi.NULL else ""
    summary = ffi.string(lib.fop_status_string(status)).decode()
    text = message or summary
    cls = InvalidInputError if status in _INPUT_STATUSES else FoptsmcError
    raise cls(text, status)


def last_error() -> str:
    return ffi.string(lib.fop_last_error()).decode()


def check_create(status: int) -> None:
    """For create/validate calls, whose detail is in fop_last_error()."""
    if status != lib.FOP_OK:
        raise_for_status(status, last_error())
