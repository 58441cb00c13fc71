# Sourced by scripts/setup.sh, test.sh, wheel_smoke.sh and .ci/run (not run on its own).
#
# foptsmc is built with pip --no-build-isolation, against the build requirements
# (pyproject.toml [build-system] requires) installed in .venv: scikit-build-core keeps its
# CMake build folder (build/py3-none-<platform>) only while the build environment stays the
# same, and an isolated build gets a new temporary one each time, so every `pip install .`
# or `pip wheel .` compiled the whole library again (about 30 s on 2 cores; three times per
# CI run: set-up, the API reference step, the wheel smoke test).  docs/packaging.md.

# fop_build_requires: install the build requirements into .venv (quick when present).
fop_build_requires() {
  local reqs
  reqs=$(.venv/bin/python - <<'PY'
import re
try:
    import tomllib
    with open("pyproject.toml", "rb") as f:
        requires = tomllib.load(f)["build-system"]["requires"]
except ImportError:  # Python 3.10: the one line of [build-system] that lists them
    text = open("pyproject.toml").read().split("[build-system]", 1)[1].split("\n[", 1)[0]
    requires = re.findall(r'"([^"]+)"', re.search(r"^requires\s*=\s*\[(.*?)\]", text,
                                                     re.S | re.M).group(1))
print("\n".join(requires))
PY
)
  # shellcheck disable=SC2086  # one requirement per line, none holds a space
  .venv/bin/python -m pip install -q $reqs
}

# fop_pip ARGS...: .venv's pip for building foptsmc, without build isolation.
fop_pip() {
  .venv/bin/python -m pip "$@" --no-build-isolation
}
