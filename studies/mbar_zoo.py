"""foptsmc_tde on every arm of the zoo (foptsmc.zoo: the Menagerie files as downloaded, file
friction + 1 N m, an unknown 1 kg payload, 10 kHz), with the per-joint default M_bar
(``new``) or the first default 0.25 diag(M(home)) (``old``: the C law's fallback, by
skipping the Python fill-in).

    python studies/mbar_zoo.py new docs/data/mbar_zoo_new.json
    python studies/mbar_zoo.py old docs/data/mbar_zoo_old.json
    python studies/mbar_zoo.py --compare docs/data/mbar_zoo_old.json docs/data/mbar_zoo_new.json
"""
import json
import sys


def run(which: str, out: str) -> None:
    from foptsmc import mbar, zoo

    if which == "old":
        mbar.fill_default = lambda law, vec, robot: (vec, None)
    rows, skipped = [], {}
    for name, path in zoo.arms().items():
        try:
            rows.extend(zoo.run_arm(path, laws=("foptsmc_tde",), rates=(1e-4,)))
        except Exception as exc:  # an arm the zoo refuses (e.g. a spring it cannot model)
            skipped[name] = str(exc)[:160]
    with open(out, "w") as f:
        json.dump({"m_bar": which, "rows": rows, "skipped": skipped}, f, indent=1)


def compare(old_path: str, new_path: str) -> str:
    old = {r["arm"]: r for r in json.load(open(old_path))["rows"]}
    new = json.load(open(new_path))

    def e(r):
        v = r["max_abs_e_after"]
        return "diverged" if v is None and r.get("error") else ("-" if v is None else f"{v:.2g}")

    def ok(r):
        return r["max_abs_e_after"] is not None and r["max_abs_e_after"] < 1e-4 and bool(r["held"])

    def peak(r):
        v = r["peak_command_over_limit"]
        return "no limits" if v is None else f"{v:.2f}"

    lines = ["| arm | first default: max abs e, held, peak cmd / limit | per-joint default |",
             "|---|---|---|"]
    for r in new["rows"]:
        a = old[r["arm"]]
        lines.append(f"| {r['arm']} | {e(a)}, {'held' if a['held'] else 'not held'}, {peak(a)} "
                     f"| {e(r)}, {'held' if r['held'] else 'not held'}, {peak(r)} |")
    n_old = sum(ok(old[r["arm"]]) for r in new["rows"])
    n_new = sum(ok(r) for r in new["rows"])
    lines.append("")
    lines.append(f"target met (max abs e < 1e-4 rad and held): first default {n_old} of "
                 f"{len(new['rows'])}, per-joint default {n_new}; skipped: "
                 + (", ".join(new["skipped"]) or "none"))
    return "\n".join(lines)


if __name__ == "__main__":
    if sys.argv[1] == "--compare":
        print(compare(sys.argv[2], sys.argv[3]))
    else:
        run(sys.argv[1], sys.argv[2])
