"""The robustness map's table: studies/panda_mujoco_robustness_map.toml's rows as a CSV and
a markdown table (max |e| after the check time, per law, frictionloss x payload, with the
guarantee monitor's verdict).

    python studies/robustness_map_table.py results/panda_mujoco_robustness_map \
        studies/published/panda_mujoco_robustness_map
"""
from __future__ import annotations

import csv
import math
import pathlib
import sys

import pyarrow.parquet as pq

COLUMNS = ("controller", "frictionloss", "payload", "max_abs_e_after_check",
           "guarantee_held", "final_abs_e", "peak_abs_tau", "saturation", "diverged", "error")


def _e(v: float) -> str:
    return "failed" if not math.isfinite(v) else f"{v:.2e}"


def _held(v: float) -> str:
    return "-" if math.isnan(v) else ("held" if v == 1.0 else "not held")


def write(results: pathlib.Path, out: pathlib.Path) -> list[pathlib.Path]:
    rows = pq.read_table(results / "results.parquet").to_pydict()
    out.mkdir(parents=True, exist_ok=True)
    n = len(rows["run"])
    csv_path = out / "robustness_map.csv"
    with csv_path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for i in range(n):
            w.writerow([rows[c][i] for c in COLUMNS])
    check = rows["check_from"][0]
    lines = [f"max |e| (rad) from t = {check:g} s (1 s smooth start + T1 + T2) to the end, "
             "MuJoCo Panda with frictionloss and a payload the controller does not know; "
             "in brackets the guarantee monitor's verdict (FoPtSMC only).", ""]
    frictions = sorted(set(rows["frictionloss"]))
    payloads = sorted(set(rows["payload"]))
    for law in dict.fromkeys(rows["controller"]):
        lines += [f"### {law}", "",
                  "| payload (kg) \\ frictionloss (N m) | " + " | ".join(f"{f:g}" for f in
                                                                    frictions) + " |",
                  "|---|" + "---|" * len(frictions)]
        for p in payloads:
            cells = []
            for fr in frictions:
                i = next(i for i in range(n) if rows["controller"][i] == law
                         and rows["frictionloss"][i] == fr and rows["payload"][i] == p)
                held = _held(rows["guarantee_held"][i])
                cells.append(_e(rows["max_abs_e_after_check"][i])
                             + ("" if held == "-" else f" ({held})"))
            lines.append(f"| {p:g} | " + " | ".join(cells) + " |")
        lines.append("")
    md_path = out / "robustness_map.md"
    md_path.write_text("\n".join(lines))
    return [csv_path, md_path]


if __name__ == "__main__":
    for p in write(pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])):
        print("wrote", p)
