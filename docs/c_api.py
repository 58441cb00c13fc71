"""The C API reference page, written from csrc/include/foptsmc.h (the header is the one
source: its comments are the documentation).

    python docs/c_api.py [OUT.md]         (default docs/api/c.md)

Also a MkDocs hook (mkdocs.yml ``hooks:``): the page is regenerated before every build, so
the site never shows a stale copy.  Each ``/* --- ... */`` banner opens a section; each
declaration is shown with the comment above it.
"""
from __future__ import annotations

import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
HEADER = ROOT / "csrc" / "include" / "foptsmc.h"
OUT = ROOT / "docs" / "api" / "c.md"

_COMMENT = re.compile(r"/\*(.*?)\*/", re.S)


def _clean(comment: str) -> str:
    lines = [re.sub(r"^\s*\* ?", "", l) for l in comment.strip("*").splitlines()]
    return "\n".join(lines).strip()


def _statements(body: str):
    """("comment", text) for comments at file level, ("code", text) for each top-level
    declaration (up to its ';', comments inside braces kept in the code)."""
    i, depth, code = 0, 0, []
    while i < len(body):
        if body.startswith("/*", i):
            j = body.index("*/", i) + 2
            if depth == 0 and not "".join(code).strip():
                yield "comment", body[i + 2:j - 2]
            elif depth == 0 and "".join(code).strip() and "\n" not in body[i:j] \
                    and body[i:j].count("\n") == 0:
                code.append(body[i:j])  # a trailing comment on the same line
            else:
                code.append(body[i:j])
            i = j
            continue
        ch = body[i]
        code.append(ch)
        depth += ch == "{"
        depth -= ch == "}"
        if ch == ";" and depth == 0:
            # the rest of the line (a trailing comment) belongs to this declaration
            k = body.find("\n", i)
            k = len(body) if k < 0 else k
            tail = body[i + 1:k]
            if tail.strip().startswith("/*") and tail.strip().endswith("*/"):
                code.append(tail)
                i = k
            yield "code", "".join(code).strip()
            code = []
        i += 1


def render(text: str) -> str:
    a = text.index("/* --- cffi-begin --- */") + len("/* --- cffi-begin --- */")
    b = text.index("/* --- cffi-end --- */")
    intro = _clean(_COMMENT.search(text).group(1))
    intro = "\n".join(l for l in intro.splitlines() if not l.startswith("foptsmc.h --"))
    out = ["# C API reference", "",
           "Generated from `csrc/include/foptsmc.h` by `docs/c_api.py` (do not edit: "
           "change the header's comments).  Every function below is exported with "
           "`FOP_API`; see the header for the macros outside the cffi block "
           "(`FOPTSMC_VERSION_*`, `FOP_FUNCTION`).", "", "```text", intro, "```", ""]
    for kind, chunk in _statements(text[a:b]):
        if kind == "comment":
            c = _clean(chunk)
            if chunk.lstrip("/* ").startswith("---") or c.startswith("---"):
                lines = c.strip("- \n").splitlines()
                first = lines[0].strip() if lines else "Section"
                heading, _, lead = first.partition(".")
                out += ["", f"## {heading.strip()}", ""]
                rest = " ".join([lead.strip(), *[l.strip() for l in lines[1:]]]).strip()
                if rest:
                    out += [rest, ""]
            elif any("  " in l.strip() for l in c.splitlines()):
                out += ["```text", c, "```", ""]  # a table in the comment: keep its columns
            else:
                out += [c, ""]
        else:
            out += ["```c", chunk.replace("FOP_API ", ""), "```", ""]
    return "\n".join(out).rstrip() + "\n"


def write(out: pathlib.Path = OUT) -> pathlib.Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    text = render(HEADER.read_text())
    if not out.exists() or out.read_text() != text:
        out.write_text(text)
    return out


def on_pre_build(config, **kwargs):  # MkDocs hook
    write()


if __name__ == "__main__":
    print(write(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else OUT))
