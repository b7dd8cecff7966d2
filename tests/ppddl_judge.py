"""Third-party judges of capel's PPDDL export (run by tests/ppddl_export_judges.rs).

usage: ppddl_judge.py MANIFEST.json

The manifest lists exports, each a domain file and problems. For every export:
  parse   pddlgym and plado parse the domain with each problem (plado also grounds it);
  cases   pddlgym's successor distribution of every listed ground action (capel's
          `ck(o)`: the exported operators of ck whose first argument is o, in the listed
          state) equals capel's (`successors`: probability per successor state, within
          1e-6; capel's default rule is no applicable operator);
  step    (when asked) pddlgym steps the problem to its goal with capel's plan: each
          step is applied (pddlgym samples its outcome) until the state changes, at most
          50 times, and the goal must hold after the last step;
  fd      (when a capel plan is given) Fast Downward (unified-planning's
          `fast-downward-opt`) plans on the all-outcomes determinisation (one classical
          action per probabilistic outcome); the plan must not be longer than capel's
          plan up to its first step with positive goal probability (a shorter plan is
          printed with `fd_shorter` and checked under capel's semantics by the caller).
Prints one JSON line per problem and a summary; exits 1 when any check failed."""
import json
import os
import re
import sys
import tempfile
import warnings

warnings.filterwarnings("ignore")

import numpy as np  # noqa: E402
from pddlgym.core import (  # noqa: E402
    _compute_new_state_from_lifted_effects, _select_operator, get_successor_state)
from pddlgym.parser import PDDLDomainParser, PDDLProblemParser  # noqa: E402
from pddlgym.structs import LiteralConjunction, ProbabilisticEffect, State  # noqa: E402
from pddlgym.inference import check_goal  # noqa: E402

TOL = 1e-6
HIDDEN = {"=", "graspable"}  # export-only predicates, not part of capel's state


# ------------------------------------------------------------------ s-expressions

def sexp(text):
    text = re.sub(r";[^\n]*", "", text)
    toks = re.findall(r"\(|\)|[^\s()]+", text)
    stack = [[]]
    for t in toks:
        if t == "(":
            stack.append([])
        elif t == ")":
            x = stack.pop()
            stack[-1].append(x)
        else:
            stack[-1].append(t)
    assert len(stack) == 1, "unbalanced parentheses"
    return stack[0][0]


def show(x):
    return x if isinstance(x, str) else "(" + " ".join(show(y) for y in x) + ")"


# ------------------------------------------------------------------ pddlgym

class Gym:
    def __init__(self, domain_file, problem_file):
        self.domain = PDDLDomainParser(domain_file, expect_action_preds=False,
                                       operators_as_actions=True)
        self.problem = PDDLProblemParser(problem_file, self.domain.domain_name,
                                         self.domain.types, self.domain.predicates,
                                         self.domain.actions)
        self.objects = {o.name: o for o in self.problem.objects}
        self.static = {lit for lit in self.problem.initial_state
                       if lit.predicate.name in HIDDEN}
        self.init = State(self.problem.initial_state, frozenset(self.problem.objects),
                          self.problem.goal)

    def state(self, atoms):
        lits = set(self.static)
        for a in atoms:
            p, *args = a.strip("()").split()
            lits.add(self.domain.predicates[p.lower()](*[self.objects[x] for x in args]))
        return State(frozenset(lits), frozenset(self.problem.objects), self.problem.goal)

    @staticmethod
    def atoms(state):
        return sorted("(" + " ".join([lit.predicate.name] + [v.name for v in lit.variables]) + ")"
                      for lit in state.literals if lit.predicate.name not in HIDDEN)

    def outcomes(self, state, action):
        """The successor distribution pddlgym steps with: its operator's parsed
        probabilistic effect, each outcome (pddlgym adds the implicit no change) applied
        with pddlgym's own effect semantics. (pddlgym's `get_successor_states` splits
        conjunctive outcomes into single literals, so it is not used.)"""
        op, assignment = _select_operator(state, action, self.domain, inference_mode="csp",
                                          require_unique_assignment=False)
        effects = op.effects.literals if isinstance(op.effects, LiteralConjunction) else [op.effects]
        plain = [e for e in effects if not isinstance(e, ProbabilisticEffect)]
        dists = [[(1.0, [])]]
        for e in effects:
            if isinstance(e, ProbabilisticEffect):
                dists.append([(float(p), o.literals if isinstance(o, LiteralConjunction) else [o])
                              for o, p in zip(e.literals, e.probabilities)])
        out = [(1.0, list(plain))]
        for d in dists:
            out = [(p * q, lits + more) for p, lits in out for q, more in d]
        return [(p, state.with_literals(_compute_new_state_from_lifted_effects(
            lits, assignment, set(state.literals)))) for p, lits in out if p > 0]

    def ground(self, state, action, obj):
        """Applicable ground operators of capel action `action` on object `obj`."""
        out = []
        for name, op in sorted(self.domain.operators.items()):
            if not re.fullmatch(re.escape(action.lower()) + r"-r\d+(-t\d+)?", name):
                continue
            pred = self.domain.predicates[name]
            first = op.params[0]
            o = self.objects[obj.lower()]
            if o.var_type != first.var_type and first.var_type != "object":
                continue
            rest = [list(v for v in self.problem.objects
                         if p.var_type in ("object", v.var_type)) for p in op.params[1:]]
            for combo in product(rest):
                lit = pred(o, *combo)
                sel, assignment = _select_operator(state, lit, self.domain,
                                                   inference_mode="csp",
                                                   require_unique_assignment=False)
                if assignment is not None:
                    out.append(lit)
        return out


def product(lists):
    if not lists:
        yield ()
        return
    for x in lists[0]:
        for rest in product(lists[1:]):
            yield (x,) + rest


def lower_atoms(atoms):
    return sorted(a.lower() for a in atoms)


def compare_case(gym, case):
    state = gym.state(case["state"])
    ops = gym.ground(state, case["action"], case["object"])
    want = {}
    for p, atoms in case["successors"]:
        key = tuple(lower_atoms(atoms))
        want[key] = want.get(key, 0.0) + p
    if len(ops) > 1:
        return f"{case['action']}({case['object']}): {len(ops)} operators apply ({', '.join(map(str, ops))}), capel applies one rule or none"
    if not ops:
        got = {tuple(lower_atoms(case["state"])): 1.0}
    else:
        got = {}
        for p, s in gym.outcomes(state, ops[0]):
            key = tuple(gym.atoms(s))
            got[key] = got.get(key, 0.0) + p
    keys = set(want) | set(got)
    bad = [k for k in keys if abs(want.get(k, 0.0) - got.get(k, 0.0)) > TOL]
    if bad:
        return (f"{case['action']}({case['object']}) in {' '.join(case['state'])}: capel "
                f"{sorted(want.items())} pddlgym {sorted(got.items())}")
    return None


def step_to_goal(gym, plan, seed=0):
    np.random.seed(seed)
    state = gym.init
    for action, obj in plan:
        if check_goal(state, gym.problem.goal):
            break
        ops = gym.ground(state, action, obj)
        if len(ops) != 1:
            return f"step {action}({obj}): {len(ops)} operators apply"
        for _ in range(50):
            nxt = get_successor_state(state, ops[0], gym.domain, inference_mode="csp")
            if nxt.literals != state.literals:
                state = nxt
                break
        else:
            return f"step {action}({obj}) changed nothing in 50 tries"
    if not check_goal(state, gym.problem.goal):
        return "goal not reached: " + " ".join(gym.atoms(state))
    return None


# ------------------------------------------------------------------ plado

def plado_parse(domain_file, problem_file):
    from plado.parser import parse_and_normalize
    from plado.semantics.task import Task
    d, p = parse_and_normalize(domain_file, problem_file)
    t = Task(d, p)
    return len(t.actions)


# ------------------------------------------------------------------ Fast Downward

def determinise(domain_file, problem_file, out_dir):
    """All-outcomes determinisation: each outcome of an action's probabilistic effect
    becomes a classical action `NAME_dJ`; the problem loses its reward and metric."""
    d = sexp(open(domain_file).read())
    out = []
    for item in d:
        if isinstance(item, list) and item and item[0] == ":requirements":
            out.append([":requirements"] + [r for r in item[1:]
                                            if r not in (":probabilistic-effects", ":rewards")])
        elif isinstance(item, list) and item and item[0] == ":action":
            name = item[1]
            props = dict(zip(item[2::2], item[3::2]))
            eff = props[":effect"]
            assert eff[0] == "and", "effect must be a top-level and"
            outcomes = []
            for e in eff[1:]:
                assert e[0] == "probabilistic", "unexpected effect " + show(e)
                outcomes += [e[i + 1] for i in range(1, len(e), 2)]
            for j, o in enumerate(outcomes):
                out.append([":action", f"{name}_d{j + 1}", ":parameters", props[":parameters"],
                            ":precondition", props[":precondition"], ":effect", o])
        else:
            out.append(item)
    p = sexp(open(problem_file).read())
    p = [x for x in p if not (isinstance(x, list) and x and x[0] in (":goal-reward", ":metric"))]
    dom, prob = os.path.join(out_dir, "det-domain.pddl"), os.path.join(out_dir, "det-problem.pddl")
    open(dom, "w").write(show(out) + "\n")
    open(prob, "w").write(show(p) + "\n")
    return dom, prob


def fd_plan(domain_file, problem_file):
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment
    get_environment().credits_stream = None
    with tempfile.TemporaryDirectory() as tmp:
        dom, prob = determinise(domain_file, problem_file, tmp)
        problem = PDDLReader().parse_problem(dom, prob)
        with OneshotPlanner(name="fast-downward-opt") as planner:
            res = planner.solve(problem)
    if res.plan is None:
        return None
    steps = []
    for a in res.plan.actions:
        name = a.action.name
        capel = re.sub(r"-r\d+(-t\d+)?_d\d+$", "", name)
        steps.append((capel, str(a.actual_parameters[0]), name))
    return steps


def main():
    manifest = json.load(open(sys.argv[1]))
    failures = []
    summary = dict(exports=0, problems=0, rejected=0, wrong_steps=0, cases=0,
                   stepped=0, fd_compared=0, fd_equal=0, fd_as_short=0, fd_failed=0)
    for ex in manifest["exports"]:
        summary["exports"] += 1
        for pr in ex["problems"]:
            summary["problems"] += 1
            label = f"{ex['name']} {pr['task']}"
            rec = dict(export=ex["name"], task=pr["task"])
            try:
                gym = Gym(ex["domain"], pr["file"])
                rec["pddlgym_operators"] = len(gym.domain.operators)
                rec["plado_actions"] = plado_parse(ex["domain"], pr["file"])
            except Exception as e:  # a rejection: report it, go on with the next
                summary["rejected"] += 1
                failures.append(f"{label}: rejected: {type(e).__name__}: {e}")
                print(json.dumps(rec | {"rejected": str(e)}))
                continue
            wrong = [m for m in (compare_case(gym, c) for c in pr.get("cases", [])) if m]
            summary["cases"] += len(pr.get("cases", []))
            if wrong:
                summary["wrong_steps"] += 1
                failures += [f"{label}: {m}" for m in wrong[:3]]
            rec["wrong_cases"] = len(wrong)
            plan = [tuple(s) for s in pr.get("plan") or []]
            if pr.get("step"):
                msg = step_to_goal(gym, plan[: pr["goal_step"] or len(plan)])
                summary["stepped"] += 1
                if msg:
                    failures.append(f"{label}: pddlgym: {msg}")
                rec["stepped"] = msg or "goal"
            if plan and pr.get("fd"):
                summary["fd_compared"] += 1
                fd = fd_plan(ex["domain"], pr["file"])
                reach = plan[: pr["goal_step"]]
                rec["capel_plan"] = [f"{a}({o})" for a, o in reach]
                rec["fd_plan"] = None if fd is None else [n for _, _, n in fd]
                if fd is None:
                    summary["fd_failed"] += 1
                    failures.append(f"{label}: Fast Downward found no plan; capel's: {rec['capel_plan']}")
                elif [(a, o) for a, o, _ in fd] == reach:
                    summary["fd_equal"] += 1
                elif len(fd) == len(reach):
                    summary["fd_as_short"] += 1
                elif len(fd) < len(reach):
                    # shorter: the Rust side checks it under capel's semantics
                    summary["fd_shorter"] = summary.get("fd_shorter", 0) + 1
                    rec["fd_shorter"] = True
                    rec["fd_steps"] = [[a, o] for a, o, _ in fd]
                else:
                    summary["fd_failed"] += 1
                    failures.append(f"{label}: Fast Downward's plan {rec['fd_plan']} differs in length from capel's {rec['capel_plan']}")
            print(json.dumps(rec))
    print("summary " + json.dumps(summary))
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
