"""The study figures (foptsmc.figures): generic rows, verdict colours, the heat map of the
published robustness map, the docs' PNGs, and reproduce's study section."""
from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from foptsmc import figures, reproduce  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
MAP = ROOT / "studies/published/panda_mujoco_robustness_map/robustness_map.csv"


def _png(path):
    from PIL import Image
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def _share(img, rgb, tol=40):
    return (np.abs(img - np.array(rgb)).max(axis=2) < tol).mean()


@pytest.mark.parametrize("value, label", [
    (True, "held"), (False, "not held"), (None, "-"), (float("nan"), "-"), (1.0, "held"),
    (0.0, "not held"), ("**not held**", "not held"), ("held", "held"), ("-", "-")])
def test_verdict_labels(value, label):
    assert figures.verdict_label(value) == label


def test_errors_by_arm_law_from_tuples_and_dicts(tmp_path):
    rows = [("zoo-a", "foptsmc", 3e-3, False), ("zoo-a", "foptsmc_tde", 2e-6, True),
            ("zoo-b", "foptsmc", float("nan"), None),  # diverged: drawn at the edge
            {"arm": "zoo-b", "law": "foptsmc_tde", "max_abs_e": 5e-7, "verdict": "held"}]
    img = _png(figures.errors_by_arm_law(rows, tmp_path / "zoo.png", title="zoo"))
    assert img.shape[1] > img.shape[0] > 200
    assert _share(img, (0x2e, 0x8b, 0x57)) > 1e-4  # held: green dots
    assert _share(img, (0xc0, 0x39, 0x2b)) > 1e-4  # not held: red dot
    held_only = _png(figures.errors_by_arm_law(rows[1:2], tmp_path / "one.png"))
    assert _share(held_only, (0xc0, 0x39, 0x2b), tol=25) < _share(img, (0xc0, 0x39, 0x2b),
                                                                  tol=25)
    with pytest.raises(ValueError):
        figures.errors_by_arm_law([], tmp_path / "none.png")


def test_a_zoo_of_arms_gets_one_panel_per_law(tmp_path):
    rows = [{"arm": f"arm{i}", "law": law, "max_abs_e": 10.0 ** -(i % 7 + 1), "verdict": i % 2,
             "variant": "10000 Hz"} for i in range(12) for law in ("foptsmc", "foptsmc_tde")]
    wide = _png(figures.errors_by_arm_law(rows, tmp_path / "zoo.png"))
    by_arm = _png(figures.errors_by_arm_law(rows[:8], tmp_path / "few.png"))
    assert wide.shape[0] > wide.shape[1] / 2  # 12 arms down the side, 2 panels across
    assert by_arm.shape[1] > 1.5 * by_arm.shape[0]  # 4 arms: 4 panels across
    data = {"rows": [{"arm": "a", "law": "foptsmc", "rate_hz": 1000, "max_abs_e_after": 1e-3,
                      "held": False, "refused": None, "error": None},
                     {"arm": "b", "law": "foptsmc", "rate_hz": 1000, "max_abs_e_after": None,
                      "held": None, "refused": "tendons", "error": None}]}
    assert figures.zoo_rows(data) == [{"arm": "a", "law": "foptsmc", "max_abs_e": 1e-3,
                                       "verdict": False, "variant": "1000 Hz"}]
    with pytest.raises(ValueError):
        figures.errors_by_arm_law(rows, tmp_path / "x.png", panels="joint")


def test_unknown_dynamics_rows_from_the_measured_data(tmp_path):
    data = json.loads((ROOT / "docs/data/unknown_dynamics-2026-12-18.json").read_text())
    rows = figures.unknown_dynamics_rows(data)
    assert len(rows) == len(data["rows"]) == 24
    assert {r["variant"] for r in rows} == {"frictionloss 0.5 N m", "frictionloss 1 N m"}
    assert figures.errors_by_arm_law(rows, tmp_path / "u.png").stat().st_size < 200_000


def test_robustness_heatmap_of_the_published_map(tmp_path):
    rows = figures.read_robustness_csv(MAP)
    assert len(rows) == 32
    path = figures.robustness_heatmap(rows, tmp_path / "map.png")
    img = _png(path)
    assert img.std() > 30 and path.stat().st_size < 200_000


def test_docs_figures_are_committed_at_a_modest_size():
    for name, doc in (("unknown_dynamics_errors.png", "unknown-dynamics.md"),
                      ("panda_robustness_map.png", "robustness-map.md")):
        path = ROOT / "docs" / "figures" / name
        assert path.is_file() and 10_000 < path.stat().st_size < 150_000, name
        assert f"figures/{name}" in (ROOT / "docs" / doc).read_text()


def test_reproduce_draws_the_studies(tmp_path, monkeypatch):
    data = json.loads((ROOT / "docs/data/unknown_dynamics-2026-12-18.json").read_text())
    (tmp_path / "unknown_dynamics.json").write_text(json.dumps(data))
    monkeypatch.chdir(ROOT)  # the published map is found from the source tree
    files = reproduce.study_figures(tmp_path)
    assert [p.name for p in files] == ["unknown_dynamics.png", "robustness_map.png"]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "unknown_dynamics.json").unlink()
    assert reproduce.study_figures(tmp_path) == []
