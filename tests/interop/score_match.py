"""Per-example likelihoods of rule files under nid_score.py (the libPRADA yardstick in
shared/peer-push), each file with its own semantics (`--binding native`).

usage: score_match.py NID_SCORE.py DATA.jsonl RULES_A RULES_B [CAPEL.json]

Prints one JSON object: experiences, the largest |log-likelihood difference| between A and
B (and, with CAPEL.json, a list of capel's own per-example likelihoods, between A and
capel), how many differ by more than 1e-6, and the total log-likelihoods. Likelihoods are
floored at p_min**2 as nid_score.py does."""
import importlib.util
import json
import math
import sys
from types import SimpleNamespace

spec = importlib.util.spec_from_file_location("nid_score", sys.argv[1])
nid = importlib.util.module_from_spec(spec)
spec.loader.exec_module(nid)

P_MIN = 1e-10
FLOOR = P_MIN ** 2


def per_example(rules_path, data_path):
    rules, defaults = nid.read_rules(rules_path)
    out = []
    for line in open(data_path):
        e = json.loads(line)
        s, t = nid.atom_set(e["before"]), nid.atom_set(e["after"])
        act = e.get("action", "push")
        args = (e["object"],)
        objects = sorted({x for _, xs in s | t for x in xs} | set(args))
        cover = []
        for r in rules:
            sub = nid.binding(r, act, args, s, objects, "native")
            if sub is not None:
                cover.append((r, sub))
                if len(cover) > 1:
                    break
        if len(cover) == 1:
            r, sub = cover[0]
            lik = sum(q for q, o in r.outcomes if nid.apply(o, sub, s) == t) + r.noise * P_MIN
        else:
            r = defaults.get(act, defaults.get(None))
            p_nc = sum(q for q, o in r.outcomes if not o) if r else 1.0
            lik = (p_nc if s == t else 0.0) + (r.noise if r else 0.0) * P_MIN
        out.append(math.log(max(lik, FLOOR)))
    return out


def compare(a, b):
    d = [abs(x - y) for x, y in zip(a, b)]
    return dict(max_abs_diff=max(d) if d else 0.0, over_1e6=sum(1 for x in d if x > 1e-6))


def main():
    data = sys.argv[2]
    a = per_example(sys.argv[3], data)
    b = per_example(sys.argv[4], data)
    res = dict(experiences=len(a), total_a=sum(a), total_b=sum(b), a_vs_b=compare(a, b))
    if len(sys.argv) > 5:
        c = [math.log(max(x, FLOOR)) for x in json.load(open(sys.argv[5]))]
        assert len(c) == len(a), "capel scored a different number of experiences"
        res["total_capel"] = sum(c)
        res["a_vs_capel"] = compare(a, c)
    worst = max(range(len(a)), key=lambda i: abs(a[i] - b[i])) if a else None
    res["worst"] = worst
    print(json.dumps(res))


if __name__ == "__main__":
    main()
