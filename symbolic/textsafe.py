"""Escaping of every string the generator writes: one function per target language.

A URDF (or MJCF, a sweep spec, a command line) is data a user downloads; its names must
never become code.  Everything :mod:`.package` and :mod:`.descriptor` write that did not
come from foptsmc itself goes through exactly one of these functions:

* :func:`c_string`  -- a C string literal (UTF-8 bytes, every byte outside a small safe
  ASCII set written as a three-digit octal escape, so nothing can end the literal and the
  bytes read back exactly, Unicode included);
* :func:`c_comment` -- text inside ``/* ... */`` (printable ASCII only, ``*`` ``\\`` ``?``
  written as ``\\xHH`` text: nothing can end the comment or splice a line);
* :func:`c_identifier` / :func:`c_identifier_decode` -- a reversible mapping of any text to a
  lower-case C identifier (identity for names that already are simple identifiers);
* :func:`cmake_string` -- a quoted CMake argument (no variable, generator-expression or list
  expansion);
* :func:`json_text`  -- JSON (ASCII only, no NaN).

The rule the tests check: in a generated file, bytes of user text appear only inside string
literals, and the file outside its string literals is the same whatever the text.
"""
from __future__ import annotations

import json
import re

#: ASCII characters a C string literal may hold unescaped.  Not ``"`` ``\\`` (syntax), not
#: ``?`` (trigraphs, ``??/`` is a backslash under -trigraphs), no control characters.
_C_STRING_SAFE = frozenset(
    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 !#$%&'()*+,-./:;<=>@[]^_`{|}~")

#: A name that :func:`c_identifier` keeps as it is: lower-case letters and digits, single
#: underscores between them, starting with a letter.
_PLAIN_IDENT = re.compile(r"^[a-z][a-z0-9]*(?:_[a-z0-9]+)*$")

#: Marker that starts every encoded (non-plain) identifier; plain ones never contain "__".
_IDENT_MARK = "u__"


def _utf8(text: str, what: str) -> bytes:
    if not isinstance(text, str):
        raise TypeError(f"{what} must be a str, got {type(text).__name__}")
    try:
        return text.encode("utf-8")
    except UnicodeEncodeError:
        raise ValueError(f"{what} {text!r} is not valid Unicode (a lone surrogate)") from None


def c_string(text: str) -> str:
    """``text`` as a C string literal whose bytes are ``text``'s UTF-8.

    Bytes outside :data:`_C_STRING_SAFE` become ``\\ooo`` (always three octal digits: an
    octal escape ends after three, unlike ``\\x``, which swallows following hex digits).
    A NUL would silently cut the C string: refused (ValueError)."""
    data = _utf8(text, "a C string")
    if b"\0" in data:
        raise ValueError(f"a C string cannot hold a NUL character: {text!r}")
    return '"' + "".join(chr(b) if chr(b) in _C_STRING_SAFE else f"\\{b:03o}"
                         for b in data) + '"'


def c_comment(text: str) -> str:
    """``text`` made safe inside a ``/* ... */`` comment: printable ASCII except ``*``,
    ``\\`` and ``?`` as is; everything else as ``\\xHH`` / ``\\uHHHH`` / ``\\UHHHHHHHH``
    text.  The result has no ``*/``, no newline and no trigraph."""
    if not isinstance(text, str):
        raise TypeError(f"comment text must be a str, got {type(text).__name__}")
    out = []
    for ch in text:
        o = ord(ch)
        if 32 <= o < 127 and ch not in "*\\?":
            out.append(ch)
        elif o < 0x100:
            out.append(f"\\x{o:02x}")
        elif o < 0x10000:
            out.append(f"\\u{o:04x}")
        else:
            out.append(f"\\U{o:08x}")
    return "".join(out)


def c_identifier(text: str) -> str:
    """A lower-case C identifier for ``text``, reversibly (:func:`c_identifier_decode`).

    A plain name (``[a-z][a-z0-9]*`` words joined by single ``_``) is returned as it is.
    Any other text becomes ``u__`` followed by its characters, where lower-case letters
    and digits stay and every other character (``_`` and Unicode included) is written
    ``_<hex code point>_``.  Plain names never contain ``__``, encoded ones always start
    with ``u__``: the two never collide."""
    if not isinstance(text, str):
        raise TypeError(f"an identifier's text must be a str, got {type(text).__name__}")
    if _PLAIN_IDENT.fullmatch(text):
        return text
    _utf8(text, "an identifier's text")
    body = "".join(ch if ("a" <= ch <= "z" or "0" <= ch <= "9") else f"_{ord(ch):x}_"
                   for ch in text)
    return _IDENT_MARK + body


def c_identifier_decode(ident: str) -> str:
    """The text :func:`c_identifier` mapped to ``ident`` (ValueError if it is not one of
    its results)."""
    if _PLAIN_IDENT.fullmatch(ident):
        return ident
    if not ident.startswith(_IDENT_MARK):
        raise ValueError(f"{ident!r} is not an identifier made by c_identifier")
    out, i, body = [], 0, ident[len(_IDENT_MARK):]
    while i < len(body):
        ch = body[i]
        if "a" <= ch <= "z" or "0" <= ch <= "9":
            out.append(ch)
            i += 1
            continue
        end = body.find("_", i + 1)
        digits = body[i + 1:end] if ch == "_" and end > i + 1 else ""
        if not re.fullmatch(r"[0-9a-f]{1,6}", digits) or int(digits, 16) > 0x10FFFF:
            raise ValueError(f"{ident!r} is not an identifier made by c_identifier")
        out.append(chr(int(digits, 16)))
        i = end + 1
    text = "".join(out)
    if c_identifier(text) != ident:
        raise ValueError(f"{ident!r} is not an identifier made by c_identifier")
    return text


def cmake_string(text: str) -> str:
    """``text`` as a quoted CMake argument: ``\\`` ``"`` ``$`` ``;`` escaped (no variable
    reference, generator expression or list split); control characters refused
    (ValueError).  (``@`` needs no escape: nothing runs configure_file on the project, and
    :func:`symbolic.package._fill` substitutes in one pass.)"""
    _utf8(text, "a CMake string")
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in text):
        raise ValueError(f"a CMake string cannot hold control characters: {text!r}")
    escaped = "".join("\\" + ch if ch in '\\"$;' else ch for ch in text)
    return '"' + escaped + '"'


def json_text(value) -> str:
    """``value`` as JSON: ASCII only (``\\uXXXX`` escapes), no NaN or infinity (ValueError),
    two-space indent, newline at the end."""
    return json.dumps(value, indent=2, ensure_ascii=True, allow_nan=False) + "\n"


__all__ = ["c_string", "c_comment", "c_identifier", "c_identifier_decode", "cmake_string",
           "json_text"]
