"""The table of benches/libprada/compare.sh from its work directory: per case, both
learners' rules, held-out log-likelihood (experiences given probability 0) and CPU
seconds; the push world's three folds summed (rules too)."""

import glob
import json
import os
import sys


def read(case):
    out = {}
    for who, rules, time in [
        ("libPRADA", "learned_rules.dat", "lp.time"),
        ("capel", "capel.rules", "capel.time"),
    ]:
        s = json.load(open(f"{case}/{rules}.json"))
        t = float(open(f"{case}/{time}").read())
        out[who] = (s["rules"], s["total_ll"], s["zero"], s["experiences"], t)
    return out


def main(work):
    cases = {}
    for d in glob.glob(f"{work}/*/"):
        name = os.path.basename(d.rstrip("/"))
        if os.path.exists(f"{d}/capel.rules.json"):
            cases[name] = read(d)
    folds = [cases.pop(k) for k in sorted(cases) if k.startswith("push-f")]
    rows = []
    if folds:
        summed = {w: tuple(sum(f[w][i] for f in folds) for i in range(5)) for w in folds[0]}
        rows.append(("push world, 3 folds of train1000", summed))
    for name in sorted(cases, key=lambda n: (n.rsplit("-", 1)[0], int(n.rsplit("-", 1)[1]))):
        scenario, n = name.rsplit("-", 1)
        rows.append((f"{scenario}, first {n} of dataset 1", cases[name]))
    print("| learned from | held-out experiences | libPRADA rules | libPRADA held-out ll (zero) "
          "| libPRADA CPU s | capel rules | capel held-out ll (zero) | capel CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, c in rows:
        lp, ca = c["libPRADA"], c["capel"]
        print(f"| {name} | {lp[3]} | {lp[0]} | {lp[1]:.1f} ({lp[2]}) | {lp[4]:.1f} "
              f"| {ca[0]} | {ca[1]:.1f} ({ca[2]}) | {ca[4]:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1])
