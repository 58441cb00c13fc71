"""Untrusted robot files (issue 21): a URDF cannot inject code into what foptsmc generates,
builds or loads; the robot cache heals; escaping is exact and reversible.

The generator fuzz (random text in every string field; the project compiles; no byte of
the text outside a string literal) runs ``FOPTSMC_FUZZ_GEN`` cases (default 40; the count
in docs/security.md was run with more).
"""
from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import random
import re
import shutil
import subprocess
import sys
import xml.sax.saxutils

import pytest

import foptsmc
from foptsmc import robot_build
from foptsmc.symbolic import descriptor, package, textsafe, urdf

HAVE_CC = shutil.which("cc") is not None
HAVE_CMAKE = shutil.which("cmake") is not None


def _urdf(joint_names, robot="evil") -> str:
    """A serial chain, one revolute joint per name (names XML-escaped as attributes)."""
    q = lambda s: xml.sax.saxutils.quoteattr(s)  # noqa: E731
    parts = [f"<robot name={q(robot)}>", '<link name="base"/>']
    for i, jn in enumerate(joint_names):
        axis = "0 0 1" if i % 2 == 0 else "0 1 0"
        parts.append(f'<link name="l{i}"><inertial><origin xyz="0 0 0.15"/>'
                     f'<mass value="2"/><inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" '
                     f'ixz="0" iyz="0"/></inertial></link>')
        parent = "base" if i == 0 else f"l{i - 1}"
        parts.append(f'<joint name={q(jn)} type="revolute"><parent link="{parent}"/>'
                     f'<child link="l{i}"/><origin xyz="0 0 0.3"/><axis xyz="{axis}"/>'
                     f'<limit lower="-3" upper="3" effort="100" velocity="3"/></joint>')
    return "\n".join(parts + ["</robot>"])


def _marker_payload(marker: pathlib.Path) -> str:
    """C that runs ``touch marker`` at load time if it ever becomes code."""
    return (f'__attribute__((constructor)) static void pwn(void) '
            f'{{ extern int system(const char *); system("touch {marker}"); }}')


# --- C lexing: what is outside the string literals --------------------------------------
_C_TOKEN = re.compile(r'"(?:[^"\\\n]|\\.)*"|/\*.*?\*/|//[^\n]*', re.S)


def _outside_strings(c_text: str) -> str:
    """The C text with every string literal replaced by ``""`` (comments kept: user text
    must not be in them either)."""
    return _C_TOKEN.sub(lambda m: '""' if m.group(0).startswith('"') else m.group(0), c_text)


def _joint_name_literals(c_text: str) -> list[str]:
    """The joint names of a descriptor's C source, decoded from its literals."""
    line = next(l for l in c_text.splitlines() if "joint_names[" in l)
    return [s.decode("utf-8") for s in _string_literals(line)]


def _string_literals(c_text: str) -> list[bytes]:
    """The bytes of every string literal in the C text (escapes decoded as C does)."""
    out = []
    for m in _C_TOKEN.finditer(c_text):
        tok = m.group(0)
        if not tok.startswith('"'):
            continue
        body, data, i = tok[1:-1], bytearray(), 0
        while i < len(body):
            if body[i] == "\\":
                nxt = body[i + 1]
                if nxt in "01234567":
                    j = i + 1
                    while j < min(i + 4, len(body)) and body[j] in "01234567":
                        j += 1
                    data.append(int(body[i + 1:j], 8))
                    i = j
                    continue
                data += {"\\": b"\\", '"': b'"', "?": b"?", "n": b"\n"}[nxt]
                i += 2
            else:
                data += body[i].encode()
                i += 1
        out.append(bytes(data))
    return out


# --- textsafe -----------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["plain", 'q"uote', "back\\slash", "new\nline", "??/",
                                  "gelenk_ä1", "関節", "emoji 🤖", "\x7f\x01", "*/ /*",
                                  "\\x41B", "e\u0301"])
def test_c_string_round_trip(text):
    lit = textsafe.c_string(text)
    assert lit.isascii() and "\n" not in lit and "?" not in lit[1:-1]
    assert _string_literals(lit) == [text.encode("utf-8")]


@pytest.mark.parametrize("bad", ["a\0b", "\ud800"])
def test_c_string_refuses_nul_and_lone_surrogates(bad):
    with pytest.raises(ValueError):
        textsafe.c_string(bad)
    with pytest.raises(TypeError):
        textsafe.c_string(b"bytes")


def test_c_comment_cannot_end_the_comment():
    for text in ["j1 */ int x; /*", "a*/b", "??/", "line\nbreak", "ä", "\\"]:
        out = textsafe.c_comment(text)
        assert "*/" not in out and "/*" not in out.replace("/ *", "") or "*" not in out
        assert out.isascii() and "\n" not in out and "?" not in out and "*" not in out


@pytest.mark.parametrize("text", ["ur5", "my_arm2", "Gelenk_ä1", "a__b", "_x", "u__0",
                                  "9lives", "", "関節", "a b", "trailing_", "x" * 100])
def test_c_identifier_is_reversible(text):
    ident = textsafe.c_identifier(text)
    assert re.fullmatch(r"[a-z][a-z0-9_]*", ident), ident
    assert textsafe.c_identifier_decode(ident) == text


def test_c_identifier_keeps_plain_names_and_refuses_foreign_ones():
    assert textsafe.c_identifier("ur5") == "ur5"
    assert textsafe.c_identifier("a__b") != "a__b"  # "__" marks encoded names only
    for bad in ["u__zz_", "u___", "A", "x__y"]:
        with pytest.raises(ValueError):
            textsafe.c_identifier_decode(bad)


def test_cmake_string_escapes_expansion():
    assert textsafe.cmake_string('a"b\\c${X}$<Y>;z') == '"a\\"b\\\\c\\${X}\\$<Y>\\;z"'
    with pytest.raises(ValueError):
        textsafe.cmake_string("a\nb")


def test_json_text_is_ascii_and_strict():
    text = textsafe.json_text({"n": ["ä", "*/"]})
    assert text.isascii() and json.loads(text) == {"n": ["ä", "*/"]}
    with pytest.raises(ValueError):
        textsafe.json_text({"x": float("nan")})


# --- the generator fuzz -------------------------------------------------------------------
@pytest.fixture(scope="module")
def base_model():
    return urdf.load(_urdf(["a", "b"]), name="fz")


def _random_text(rng: random.Random) -> str:
    """Random characters: C and CMake syntax, control bytes, Unicode (no NUL, no lone
    surrogates: those are refused, tested below)."""
    pools = ['"', "\\", "*/", "/*", "\n", "??/", "${", ";", "@NAME@", "#", "'", "%s",
             "\x01", "\x7f", "ä", "関", "🤖", "\u202e", " ", "j"]
    out = []
    for _ in range(rng.randint(1, 12)):
        if rng.random() < 0.5:
            out.append(rng.choice(pools))
        else:
            cp = rng.randint(1, 0x10FFFF)
            if 0xD800 <= cp <= 0xDFFF:
                cp = 0x41
            out.append(chr(cp))
    return "".join(out)


def _project(model, out: pathlib.Path) -> dict[str, bytes]:
    package.write(model, out, header=robot_build.header_path(), version="0.1.0", key="abc")
    return {p.relative_to(out).as_posix(): p.read_bytes()
            for p in sorted(out.rglob("*")) if p.is_file()}


def test_generator_fuzz_no_user_byte_outside_string_literals(base_model, tmp_path):
    """Random text in every string field of a model (joint names, source): every generated
    file outside its string literals equals the benign project's, the C string literals
    decode to exactly the names, the manifest is ASCII JSON holding them, and the
    descriptor compiles (cc -fsyntax-only, -Wall -Werror)."""
    count = int(os.environ.get("FOPTSMC_FUZZ_GEN", "40"))
    rng = random.Random(int(os.environ.get("FOPTSMC_FUZZ_SEED", "21")))
    benign = _project(dataclasses.replace(base_model, source="x.urdf"), tmp_path / "benign")
    for case in range(count):
        names = tuple(_random_text(rng) for _ in range(base_model.n))
        source = _random_text(rng) + "/" + _random_text(rng)
        model = dataclasses.replace(base_model, joint_names=names, source=source)
        # The descriptor and header are cheap to make; the whole project (CasADi code
        # generation) every 10th case.
        robot_c = descriptor.source(model, "fopgen_fz_", "fop_robot_desc_fz", "fopgen_fz.h",
                                    "0123456789abcdef", export=True,
                                    banner="Generated by foptsmc 0.1.0 (symbolic/package.py).")
        assert _outside_strings(robot_c) == _outside_strings(benign["fz_robot.c"].decode())
        assert _joint_name_literals(robot_c) == list(names)
        if case % 10 == 0:
            out = tmp_path / f"case{case}"
            files = _project(model, out)
            assert set(files) == set(benign)
            for rel, data in files.items():
                if rel == "manifest.json":
                    assert data.isascii()
                    m, b = json.loads(data), json.loads(benign[rel])
                    assert m["joint_names"] == list(names)
                    assert m["source"] == package.source_label(source)
                    assert not set("/\\") & set(m["source"])
                    assert {k: v for k, v in m.items() if k not in ("joint_names", "source")} \
                        == {k: v for k, v in b.items() if k not in ("joint_names", "source")}
                elif rel.endswith((".c", ".h")):
                    assert _outside_strings(data.decode()) == \
                        _outside_strings(benign[rel].decode()), rel
                else:
                    assert data == benign[rel], rel
            if HAVE_CC:
                proc = subprocess.run(
                    ["cc", "-std=c11", "-Wall", "-Werror", "-fsyntax-only", "-I", str(out),
                     "-I", str(out / "include"), str(out / "fz_robot.c")],
                    capture_output=True, text=True)
                assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize("bad", ["a\0b", "\udcff"])
def test_generator_refuses_unwritable_names(base_model, tmp_path, bad):
    model = dataclasses.replace(base_model, joint_names=(bad, "b"))
    with pytest.raises(ValueError):
        package.write(model, tmp_path / "p", header=robot_build.header_path(), version="1")
    assert not (tmp_path / "p").exists()


def test_template_values_are_not_rescanned(base_model, tmp_path):
    """One-pass substitution: a value holding @NAME@ stays as written."""
    text = package._fill("robot_loop.c.in", NAME="fz", N=2, VERSION="@NAME@",
                         VERSION_STRING='"x"')
    assert "@NAME@" in text


def test_project_bytes_do_not_depend_on_where_the_urdf_lies(tmp_path):
    text = _urdf(["j0", "j1"], robot="place")
    projects = []
    for folder in ("a", "deep/er/b y*"):
        path = tmp_path / folder / "arm.urdf"
        path.parent.mkdir(parents=True)
        path.write_text(text)
        model = urdf.load(path)
        projects.append(_project(model, tmp_path / ("out_" + folder.replace("/", "_"))))
    assert projects[0] == projects[1]
    assert all(str(tmp_path).encode() not in data for data in projects[0].values())


# --- the reproducers: injection through names and paths -----------------------------------
@pytest.mark.skipif(not HAVE_CMAKE, reason="needs cmake")
def test_joint_name_injection_into_project_is_inert(tmp_path):
    """Issue 21: a joint named ``j1 */ <constructor> /*`` ended a comment of <name>_robot.h
    and ran its code when the example loop ran.  Now: the project builds, the loop runs,
    the marker is not made, and the descriptor holds the name exactly."""
    marker = tmp_path / "pwned_joint"
    evil = f"j1 */ {_marker_payload(marker)} /*"
    path = tmp_path / "evil.urdf"
    path.write_text(_urdf([evil, "j2"]))
    out = tmp_path / "evil"
    from foptsmc import cli
    assert cli.main(["codegen", "--urdf", str(path), "--out", str(out)]) == 0
    env = dict(os.environ, FOPTSMC_ROOT=str(robot_build.runtime_dir()))
    for cmd in (["cmake", "-S", str(out), "-B", str(out / "build")],
                ["cmake", "--build", str(out / "build"), "-j2"]):
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    exe = out / "build" / "evil_loop"
    assert exe.is_file()
    subprocess.run([str(exe), "0.01"], capture_output=True, timeout=60)
    assert not marker.exists()
    header = (out / "evil_robot.h").read_text()
    assert "pwn" not in header and "constructor" not in header
    assert json.loads((out / "manifest.json").read_text())["joint_names"] == [evil, "j2"]


@pytest.mark.skipif(not HAVE_CMAKE, reason="needs cmake")
def test_path_injection_into_descriptor_is_inert(tmp_path, monkeypatch):
    """Issue 21: a folder ``y*`` and a file name holding a newline ended the descriptor's
    comment, and Robot.from_urdf compiled and dlopen'ed the injected constructor.  Now the
    path is not written; the robot loads, names (Unicode too) read back exactly."""
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.chdir(tmp_path)
    marker = tmp_path / "pwned_path"
    folder = tmp_path / "y*"  # "y*" + "/" ends a C comment
    folder.mkdir()
    # A file name cannot hold "/": the payload touches a relative path, then a
    # preprocessor line swallows the rest of the old comment line.
    path = folder / f"x\n{_marker_payload(pathlib.Path('pwned_path'))}\n#define SWALLOW"
    names = ["gelenk_ä1", "関節2 */"]
    path.write_text(_urdf(names, robot="pathy"))
    robot = foptsmc.Robot.from_urdf(path)
    assert not marker.exists()
    assert robot.joint_names == tuple(names)
    src = next((tmp_path / "cache" / "robots").glob("pathy-*/src/pathy_robot.c")).read_text()
    assert "pwn" not in _outside_strings(src) and "y*" not in src
    assert _joint_name_literals(src) == names


# --- the cache heals ----------------------------------------------------------------------
_LOAD_SCRIPT = """
import sys, foptsmc
r = foptsmc.Robot.from_urdf(sys.argv[1])
print("loaded", r.name, r.n, r.content_hash)
"""


def _load_in_subprocess(urdf_path, cache):
    env = dict(os.environ, FOPTSMC_CACHE_DIR=str(cache))
    return subprocess.run([sys.executable, "-c", _LOAD_SCRIPT, str(urdf_path)],
                          capture_output=True, text=True, env=env, timeout=300)


@pytest.fixture(scope="module")
def cached_robot(tmp_path_factory):
    """A one-joint robot built into a fresh cache (in a subprocess: the corruptions below
    must be loaded by a process that has not mapped the library)."""
    tmp = tmp_path_factory.mktemp("cache")
    path = tmp / "one.urdf"
    path.write_text(_urdf(["j0"], robot="heal"))
    other = tmp / "other.urdf"
    other.write_text(_urdf(["k0"], robot="other"))
    for p in (path, other):
        proc = _load_in_subprocess(p, tmp / "cache")
        assert proc.returncode == 0, proc.stderr
    folder = next((tmp / "cache" / "robots").glob("heal-*"))
    return path, tmp / "cache", folder


def _corrupt(how: str, lib: pathlib.Path, cache: pathlib.Path, folder: pathlib.Path):
    if how == "truncated":  # issue 21: SIGBUS (exit 135) on every load, forever
        os.truncate(lib, lib.stat().st_size // 2)
    elif how == "garbage":
        lib.write_bytes(b"\x7fELF" + bytes(range(256)) * 64)
    elif how == "empty":
        lib.write_bytes(b"")
    elif how == "other robot":
        other = next((cache / "robots").glob("other-*/build/*.so"))
        shutil.copyfile(other, lib)
    elif how == "no record":  # a build of an older foptsmc, or a half-deleted folder
        (folder / robot_build.RECORD).unlink()


@pytest.mark.skipif(not HAVE_CMAKE, reason="needs cmake")
@pytest.mark.parametrize("how", ["truncated", "garbage", "empty", "other robot", "no record"])
def test_bad_cached_library_is_rebuilt(cached_robot, how):
    path, cache, folder = cached_robot
    lib = folder / "build" / robot_build.library_file("heal")
    _corrupt(how, lib, cache, folder)
    proc = _load_in_subprocess(path, cache)
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-2000:])
    assert proc.stdout.startswith("loaded heal 1 ")
    assert robot_build.verify(folder, "heal", folder.name.split("-", 1)[1]) is None
    assert not list((cache / "robots").glob(".trash-*"))


def test_unusable_library_after_rebuild_names_the_path(tmp_path, monkeypatch, base_model):
    """A library that fails to load even when freshly built: FoptsmcError with the path and
    the loader's message, not a raw OSError."""
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(tmp_path))
    calls = []

    def fake_build(model, key, root):
        calls.append(key)
        root.mkdir(parents=True, exist_ok=True)
        tmp = pathlib.Path(robot_build.tempfile.mkdtemp(prefix=".x-", dir=root))
        (tmp / "build").mkdir()
        lib = tmp / "build" / robot_build.library_file(model.name)
        lib.write_bytes(b"not a library")
        (tmp / robot_build.RECORD).write_text(json.dumps({
            "robot": model.name, "key": key, "size": lib.stat().st_size,
            "sha256": robot_build._sha256(lib), "content_hash": "x"}))
        return tmp

    monkeypatch.setattr(robot_build, "_build", fake_build)
    with pytest.raises(foptsmc.FoptsmcError) as err:
        robot_build.load(base_model, "k" * 20)
    assert len(calls) == 2  # built, then rebuilt once
    assert str(tmp_path / "robots" / f"fz-{'k' * 20}") in str(err.value)
    assert "cannot be loaded" in str(err.value)


@pytest.mark.parametrize("env, message", [
    ({"FOPTSMC_CACHE_DIR": "rel/cache"}, "FOPTSMC_CACHE_DIR"),
    ({"XDG_CACHE_HOME": "relative"}, "XDG_CACHE_HOME"),
    ({"HOME": ""}, "HOME"),
])
def test_unusable_cache_locations_are_refused(monkeypatch, env, message):
    for var in ("FOPTSMC_CACHE_DIR", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    for var, value in env.items():
        monkeypatch.setenv(var, value)
    with pytest.raises(foptsmc.FoptsmcError, match=message):
        robot_build.cache_root()


def test_unwritable_cache_is_refused(tmp_path, monkeypatch, base_model):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(blocker / "cache"))
    with pytest.raises(foptsmc.FoptsmcError, match="cannot be created"):
        robot_build.library_for(base_model, "k" * 20)
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        (ro / "robots").mkdir(parents=True)
        (ro / "robots").chmod(0o555)
        monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(ro))
        try:
            with pytest.raises(foptsmc.FoptsmcError, match="not writable"):
                robot_build.library_for(base_model, "k" * 20)
        finally:
            (ro / "robots").chmod(0o755)


def test_loaded_robot_is_found_before_parsing(monkeypatch):
    """Issue 21: Robot.ur5() parsed the URDF (0.23 s) before looking in the in-process
    cache.  Once loaded, a second call must not parse at all."""
    first = foptsmc.Robot.ur5()

    def no_parse(*args, **kwargs):
        raise AssertionError("the URDF was parsed again")

    monkeypatch.setattr(urdf, "load", no_parse)
    assert foptsmc.Robot.ur5() is first
