"""The robot package's instruction-set clones (symbolic/templates/CMakeLists.txt.in) compute
what the baseline build computes, bit for bit.

The template compiles every generated function twice, for AVX and for the baseline
(``target_clones``), and the loader picks one by the CPU.  AVX without FMA must change no
result: here the Panda's generated plant (ABA) and inverse dynamics are compiled three ways
-- baseline, ``-mavx``, and with the template's clone macro -- and run on the same
pseudo-random states; every output double must be identical."""
from __future__ import annotations

import pathlib
import platform
import re
import shutil
import subprocess

import pytest

from foptsmc import robots
from foptsmc.symbolic import codegen, functions, urdf

TEMPLATE = (pathlib.Path(__file__).resolve().parents[1] / "symbolic" / "templates"
            / "CMakeLists.txt.in")

DRIVER = r"""
#include <stdio.h>
#include <string.h>
typedef long long int casadi_int;
int iso_plant(const double **, double **, casadi_int *, double *, int);
int iso_inverse_dynamics(const double **, double **, casadi_int *, double *, int);
int iso_plant_work(casadi_int *, casadi_int *, casadi_int *, casadi_int *);
static unsigned long long s = 88172645463325252ULL;
static double uniform(double lo, double hi) {  /* xorshift64: the same states everywhere */
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    return lo + (hi - lo) * (double)(s >> 11) / 9007199254740992.0;
}
int main(void) {
    double w[4096], q[7], qd[7], tau[7], a[7], out[7], p[8] = {1.0}, t = 0.0;
    casadi_int iw[64];
    for (int k = 0; k < 500; ++k) {
        for (int i = 0; i < 7; ++i) {
            q[i] = uniform(-3.5, 3.5); qd[i] = uniform(-2.5, 2.5);
            tau[i] = uniform(-80.0, 80.0); a[i] = uniform(-20.0, 20.0);
        }
        const double *arg[5] = {&t, q, qd, tau, p};
        double *res[1] = {out};
        if (iso_plant(arg, res, iw, w, 0)) return 1;
        fwrite(out, sizeof out, 1, stdout);
        const double *arg2[3] = {q, qd, a};
        if (iso_inverse_dynamics(arg2, res, iw, w, 0)) return 1;
        fwrite(out, sizeof out, 1, stdout);
    }
    return 0;
}
"""


def _clone_macro() -> str:
    """The attribute the template gives CASADI_SYMBOL_EXPORT (read from the template)."""
    text = TEMPLATE.read_text()
    m = re.search(r'set\(_fop_clones "(.*)"\)', text)
    assert m, "the template's clone attribute"
    return m.group(1).replace('\\"', '"')


def _has_avx() -> bool:
    try:
        return " avx " in " " + pathlib.Path("/proc/cpuinfo").read_text().replace("\n", " ")
    except OSError:
        return False


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64") or shutil.which("cc") is None
                    or not _has_avx(), reason="needs x86-64 with AVX and a C compiler")
def test_avx_and_baseline_builds_agree_bit_for_bit(tmp_path):
    model = urdf.load(robots.path("panda"))
    fns = functions.robot_functions(model, "iso_")
    codegen.emit([fns["plant"], fns["inverse_dynamics"]], tmp_path, "iso")
    (tmp_path / "driver.c").write_text(DRIVER)
    (tmp_path / "clones.h").write_text(f"#define CASADI_SYMBOL_EXPORT {_clone_macro()}\n")
    builds = {"baseline": [], "avx": ["-mavx"], "clones": ["-include", str(tmp_path / "clones.h")]}
    outputs = {}
    for name, flags in builds.items():
        exe = tmp_path / name
        subprocess.run(["cc", "-O3", "-fno-math-errno", "-w", *flags, "-o", str(exe),
                        str(tmp_path / "driver.c"), str(tmp_path / "iso.c"), "-lm"],
                       check=True, capture_output=True)
        outputs[name] = subprocess.run([str(exe)], check=True, capture_output=True).stdout
    assert len(outputs["baseline"]) == 500 * 2 * 7 * 8
    assert outputs["avx"] == outputs["baseline"]
    assert outputs["clones"] == outputs["baseline"]
    if shutil.which("nm"):  # the clone build holds both versions
        symbols = subprocess.run(["nm", str(tmp_path / "clones")], check=True,
                                 capture_output=True, text=True).stdout
        assert "iso_plant.avx" in symbols and "iso_plant.default" in symbols


def test_template_clones_only_where_checked():
    text = TEMPLATE.read_text()
    # an option to turn it off, a compile-and-link check first, no FMA in the target list
    assert "option(FOPTSMC_ROBOT_CLONES" in text
    assert "check_c_source_compiles" in text and "FOPTSMC_ROBOT_HAVE_CLONES" in text
    assert "fma" not in _clone_macro() and "avx2" not in _clone_macro()
