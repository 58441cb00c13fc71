"""The HTML run report (foptsmc.report): self-contained, the verdict and its reasons, the
monitor's fields read generically, saved runs, and the page in a real headless Chromium
(0 console messages, a screenshot that is not blank, the verdict in the rendered DOM)."""
from __future__ import annotations

import dataclasses
import json
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest

import foptsmc
from foptsmc import report, report_plots, saved_run
from foptsmc.cli import main

plotly = pytest.importorskip("plotly")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="Debian's chromium is not installed (scripts/setup.sh installs "
                             "it: apt-get install chromium)")


@pytest.fixture(scope="module")
def paper_run():
    return foptsmc.simulate(t_final=3.0)  # past T1 + T2 = 2.88 s: the monitor can say HELD


def test_envelope_keeps_every_peak_and_is_small():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 10, 100_001)
    y = rng.normal(size=t.size) * 1e-3
    spikes = rng.choice(t.size, 25, replace=False)
    y[spikes] = 5.0
    tt, yy = report_plots.envelope(t, y, buckets=1000)
    assert len(tt) <= 2000 and np.all(np.diff(tt) >= 0)
    edges = np.linspace(0, t.size, 1001).astype(int)
    buckets = set(np.searchsorted(edges, spikes, side="right") - 1)
    assert np.count_nonzero(yy == 5.0) == len(buckets) >= 20  # every spike's bucket shows it
    assert set(tt[yy == 5.0]) <= set(t[spikes])
    assert yy.min() == y.min()
    small_t, small_y = report_plots.envelope(t[:100], y[:100], buckets=1000)
    assert np.array_equal(small_y, y[:100])


def test_report_is_self_contained_with_verdict_plots_and_options(paper_run, tmp_path):
    path = report.write(paper_run, tmp_path / "run.html")
    text = path.read_text()
    assert "Guarantee HELD" in text and 'class="verdict held"' in text
    assert not re.search(r"<script[^>]+src=", text)  # nothing fetched: no CDN, no file
    assert not re.search(r"<link[^>]+href=", text)
    assert "Plotly.newPlot" in text and text.count('class="plot"') == 3
    assert "tracking error |e_i|(t)" in text and "T1 + T2" in text
    assert "sliding variable |sigma_i|(t)" in text and "layer 0.0037" in text
    assert "<th>controller</th><td><code>foptsmc</code>" in text
    assert "sigma_reached_at" in text  # the monitor's fields
    # The PUMA's own limits are drawn for reference (the paper's run does not clip).
    assert "the robot&#x27;s limits (not applied in this run)" in text or \
        "the robot's limits (not applied in this run)" in text


def test_not_held_lists_the_reasons_and_new_monitor_fields_appear(tmp_path):
    run = foptsmc.simulate(t_final=1.0)  # ends before T1 + T2
    page = report.html_page(run)
    assert "Guarantee NOT HELD" in page and "before T1 + T2" in page

    @dataclasses.dataclass
    class Richer:  # a monitor with a field the report has never seen
        held: bool
        t_band: float
        t_sigma: float
        sigma_layer: float
        band: float
        check_labels: tuple

    run.guarantee = Richer(False, 2.88, 1.06, 0.0037, 1e-4, ("sigma by T2", "band after"))
    page = report.html_page(run)
    assert "check_labels" in page and "band after" in page
    none = foptsmc.simulate(controller="computed_torque", t_final=0.2)
    page = report.html_page(none)
    assert 'class="verdict none"' in page and "computed torque has no sliding surface" in page


def test_a_joint_name_cannot_close_the_script(paper_run):
    import copy

    run = copy.copy(paper_run)
    run.guarantee = dataclasses.replace(
        paper_run.guarantee, joint_names=("</script><script>alert(1)</script>", "b", "c"))
    page = report.html_page(run)
    assert "<script>alert(1)" not in page and "&lt;/script&gt;" in page


def test_cli_run_report_and_report_of_the_saved_run(tmp_path):
    html = tmp_path / "run.html"
    rc = main(["run", "--t-final", "3", "--bench-cycles", "0", "--out", str(tmp_path),
               "--report", str(html)])
    assert rc == 0 and html.is_file()
    npz = next(tmp_path.glob("*.npz"))
    saved = saved_run.load(npz)
    assert saved.guarantee.held is True and saved.controller == "foptsmc"
    again = tmp_path / "again.html"
    assert main(["report", str(npz), "--out", str(again)]) == 0
    text = again.read_text()
    assert "Guarantee HELD" in text and "every per-joint check passed" in text
    assert main(["report", str(npz), "--out", str(tmp_path / "x.txt")]) == 2
    assert main(["report", str(tmp_path / "none.npz"), "--out", str(again)]) == 2  # usage


def test_saved_run_without_meta_loads_without_a_verdict(tmp_path, paper_run):
    path = tmp_path / "old.npz"
    np.savez(path, **{k: getattr(paper_run, k) for k in saved_run.SERIES},
             scenario=json.dumps({"dt": 1e-4, "log_every": 1}))
    run = saved_run.load(path)
    assert run.guarantee is None and "saved without" in run.guarantee_reason
    assert 'class="verdict none"' in report.html_page(run)


# --- in a real browser ------------------------------------------------------------------------
def _chromium(url: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                           "--no-first-run", "--hide-scrollbars", *args, url],
                          capture_output=True, text=True, timeout=240)


def _check_in_browser(page: pathlib.Path, shot: pathlib.Path, verdict: str) -> np.ndarray:
    url = page.resolve().as_uri()
    # One browser run: the screenshot, the DOM after the scripts ran (stdout), the
    # console (stderr, every console.* message and uncaught error as a CONSOLE line).
    r = _chromium(url, f"--screenshot={shot}", "--dump-dom", "--window-size=1200,1800",
                  "--enable-logging=stderr", "--v=0")
    assert shot.is_file(), r.stderr[-2000:]
    console = [ln for ln in r.stderr.splitlines() if "CONSOLE" in ln]
    assert console == [], console  # no console message at all, errors included
    from PIL import Image
    img = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert img.shape[:2] == (1800, 1200)
    assert img.std() > 20  # not a blank page
    assert (img.sum(axis=2) < 600).mean() > 0.03  # ink: text, axes, traces
    colored = (np.abs(img[..., 0] - img[..., 2]) > 60).mean()
    assert colored > 0.003, colored  # coloured traces and the verdict box were drawn
    dom = r.stdout
    assert verdict in dom
    assert dom.count('class="main-svg"') >= 3  # plotly.js ran and drew the three plots
    return img


@pytest.mark.slow
@needs_chromium
def test_paper_report_in_headless_chromium(paper_run, tmp_path):
    page = report.write(paper_run, tmp_path / "paper.html")
    _check_in_browser(page, tmp_path / "paper.png", "Guarantee HELD")


@pytest.mark.slow
@needs_chromium
def test_mujoco_arm_report_with_its_video_in_headless_chromium(tmp_path):
    pytest.importorskip("mujoco")
    pytest.importorskip("imageio_ffmpeg")
    from foptsmc import video

    path = foptsmc.robots.mjcf_path("panda")
    run = foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(path),
                           plant=foptsmc.MujocoPlant(path, timestep=1e-4), t_final=1.0,
                           log_every=10)
    clip = video.render(run, tmp_path / "run.mp4", fps=10, width=320, height=240,
                        progress=False)
    page = report.write(run, tmp_path / "panda.html", video=clip)
    assert "data:video/mp4;base64," in page.read_text()
    _check_in_browser(page, tmp_path / "panda.png", "Guarantee NOT HELD")
