"""The study figures under docs/figures/ (committed PNGs, modest size), from the measured
data the docs quote: the unknown-dynamics table (docs/data/unknown_dynamics-2026-12-18.json,
docs/unknown-dynamics.md) and the friction x payload map
(studies/published/panda_mujoco_robustness_map/robustness_map.csv, docs/robustness-map.md)
and the zoo (docs/data/zoo-2026-12-25.json, docs/zoo.md).

    .venv/bin/python scripts/docs_figures.py
"""
from __future__ import annotations

import json
import pathlib

from foptsmc import figures

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "figures"


def main() -> list[pathlib.Path]:
    data = json.loads((ROOT / "docs/data/unknown_dynamics-2026-12-18.json").read_text())
    paths = [figures.errors_by_arm_law(
        figures.unknown_dynamics_rows(data), OUT / "unknown_dynamics_errors.png",
        title="MuJoCo Menagerie arms, unknown friction and 1 kg payload: max |e| after "
              "1 s + T1 + T2")]
    rows = figures.read_robustness_csv(
        ROOT / "studies/published/panda_mujoco_robustness_map/robustness_map.csv")
    paths.append(figures.robustness_heatmap(
        rows, OUT / "panda_robustness_map.png",
        title="MuJoCo Panda: max |e| after 3.96 s, frictionloss x payload (monitor's verdict)"))
    zoo = json.loads((ROOT / "docs/data/zoo-2026-12-25.json").read_text())
    paths.append(figures.errors_by_arm_law(
        figures.zoo_rows(zoo), OUT / "zoo_errors.png", panels="law",
        title="Menagerie arms as downloaded (file friction + 1 N m, unknown 1 kg payload): "
              "max |e| after 1 s + T1 + T2"))
    return paths


if __name__ == "__main__":
    for p in main():
        print(f"wrote {p} ({p.stat().st_size // 1024} KiB)")
