"""The README's examples are the files under examples/ (and those run), and no document
cites a folder a clone does not have."""
from __future__ import annotations

import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
pytestmark = pytest.mark.skipif(not README.is_file() or not (ROOT / "examples").is_dir(),
                                reason="needs the source tree")


def _block(lang: str) -> str:
    blocks = re.findall(rf"```{lang}\n(.*?)```", README.read_text(), re.S)
    assert len(blocks) == 1, f"README has {len(blocks)} {lang} blocks"
    return blocks[0]


def _without_header(path: pathlib.Path, comment: str) -> str:
    text = path.read_text()
    if comment == '"""':
        return text.split('"""', 2)[2].lstrip("\n")
    return text.split("*/", 1)[1].lstrip("\n")


def test_readme_python_example_is_the_example_file_and_runs(tmp_path):
    path = ROOT / "examples" / "readme_example.py"
    assert _block("python") == _without_header(path, '"""')
    out = subprocess.run([sys.executable, str(path)], capture_output=True, text=True,
                         cwd=tmp_path, check=True).stdout
    m = re.search(r"max \|e\| after T1 \+ T2 = 2\.880 s: ([0-9.e+-]+) rad", out)
    assert m and float(m.group(1)) < 1e-4, out
    assert re.search(r"tau\(0\) = \[ *[-0-9.]+ +[-0-9.]+ +[-0-9.]+\] N m", out), out


def test_readme_c_example_is_the_example_file():
    """ctest builds and runs examples/readme_example.c (readme_example)."""
    assert _block("c") == _without_header(ROOT / "examples" / "readme_example.c", "/*")
    assert "readme_example" in (ROOT / "examples" / "CMakeLists.txt").read_text()


def test_readme_examples_are_short():
    assert len(_block("python").strip().splitlines()) <= 12
    assert len(_block("c").strip().splitlines()) <= 18


def test_no_document_cites_the_reference_folder():
    cited = []
    for path in [README, *sorted((ROOT / "docs").glob("*.md")),
                 *sorted(ROOT.glob("bindings/foptsmc/**/*.py")),
                 *sorted(ROOT.glob("symbolic/*.py")), *sorted(ROOT.glob("csrc/**/*.[ch]*"))]:
        if "shared/reference" in path.read_text():
            cited.append(str(path.relative_to(ROOT)))
    assert cited == []
