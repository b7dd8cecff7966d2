"""Third-party judges of capel's PPDDL export (run by tests/ppddl_export_judges.rs).

usage: ppddl_judge.py MANIFEST.json

The manifest lists exports, each a domain file (`form`: "actions", one action per
learned action with conditional effects, or "rules", one action per rule) and problems.
For every export:
  parse   plado parses and grounds the domain with each problem; pddlgym parses it
          (pddlgym 0.0.7 has no conditional effects: an "actions" export it rejects for
          `when` alone is counted as `pddlgym_no_when`, any other rejection fails);
  cases   plado's successor distribution of every listed ground action (capel's
          `ck(o)`: the exported actions of ck whose first argument is o that plado's
          grounder finds applicable in the listed state) equals capel's (`successors`:
          probability per successor state, within 1e-6; capel's default rule is no
          applicable action or no effect). plado, not pddlgym, because pddlgym evaluates
          quantified preconditions by calling SWI-Prolog once per ground action;
  step    (when asked) plado steps the problem to its goal with capel's plan: each
          step is applied (its outcome sampled) until the state changes, at most 50
          times, and the goal must hold after the last step; pddlgym does the same on
          "rules" exports, its result recorded (`pddlgym_stepped_to_goal`), not judged;
  fd      (when a capel plan is given) Fast Downward (the driver up-fast-downward
          ships, `astar(blind())`, optimal) plans on the all-outcomes determinisation
          (one classical action per probabilistic outcome, see `determinise`); the plan
          must not be longer than capel's plan up to its first step with positive goal probability
          (a shorter plan is printed with `fd_shorter` and checked under capel's
          semantics by the caller).
Prints one JSON line per problem and a summary; exits 1 when any check failed."""
import json
import os
import re
import sys
import tempfile
import time
import warnings

warnings.filterwarnings("ignore")

import numpy as np  # noqa: E402
from pddlgym.core import _select_operator, get_successor_state  # noqa: E402
from pddlgym.parser import PDDLDomainParser, PDDLProblemParser  # noqa: E402
from pddlgym.structs import State  # noqa: E402
from pddlgym.inference import check_goal  # noqa: E402
import pddlgym.prolog_interface as _prolog  # noqa: E402


def _swipl_output(cmd, _getoutput=_prolog.subprocess.getoutput):
    """pddlgym reads SWI-Prolog's stdout and stderr together as variable bindings. A
    swipl that halts while its garbage-collector thread is still busy (under load) adds
    "The following threads wouldn't die: [gc]" to stderr, which pddlgym then takes for a
    binding and fails on. Drop that line, and only that one: pddlgym still sees every
    error and warning."""
    out = _getoutput(cmd)
    return "\n".join(line for line in out.split("\n") if "wouldn't die" not in line)


_prolog.subprocess.getoutput = _swipl_output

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

    def ground(self, state, action, obj):
        """Applicable ground operators of capel action `action` on object `obj`."""
        out = []
        for name, op in sorted(self.domain.operators.items()):
            if not re.fullmatch(action_pattern(action), name):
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
                                                   inference_mode="infer",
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


def action_pattern(action):
    """The exported actions of capel action `action`: `ck` (one action per learned
    action) or `ck-rN`, `ck-rN-tJ` (one per rule and typing)."""
    return re.escape(action.lower()) + r"(-r\d+(-t\d+)?)?"


def lower_atoms(atoms):
    return sorted(a.lower() for a in atoms)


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
            nxt = get_successor_state(state, ops[0], gym.domain, inference_mode="infer")
            if nxt.literals != state.literals:
                state = nxt
                break
        else:
            return f"step {action}({obj}) changed nothing in 50 tries"
    if not check_goal(state, gym.problem.goal):
        return "goal not reached: " + " ".join(gym.atoms(state))
    return None


# ------------------------------------------------------------------ plado

def pruned(task, conditions):
    """`task` with only the derived predicates that `conditions` refer to, directly or
    through other derived predicates. plado compiles every derived predicate of the
    task into the datalog program of each action (its `SuccessorGenerator` builds one
    program per action); the others cannot change what the program derives for these
    conditions (stratified datalog: a relation depends only on the ones it refers to),
    so leaving them out gives the same successors in a fraction of the time (an
    export's `forall`s and `or`s become hundreds of derived predicates, a few per
    action)."""
    import copy
    by_id = {}
    for dp in task.derived_predicates:
        by_id.setdefault(dp.id, []).append(dp)

    def refs(cond):
        return {a.predicate for a in (*cond.atoms, *cond.negated_atoms)}

    todo = set().union(*(refs(c) for c in conditions)) if conditions else set()
    seen = set()
    while todo:
        r = todo.pop()
        if r in seen:
            continue
        seen.add(r)
        for dp in by_id.get(r, []):
            todo |= refs(dp.condition) - seen
    out = copy.copy(task)
    out.derived_predicates = tuple(dp for dp in task.derived_predicates if dp.id in seen)
    return out


class Successors:
    """plado's `SuccessorGenerator`, each action's generator built over the derived
    predicates that action's effect conditions use (`pruned`)."""

    def __init__(self, task):
        from plado.semantics.successor_generator import ActionSuccessorGenerator
        self.gens = []
        for action in task.actions:
            conds = [ce.condition for eff in action.effect.effects
                     for _, out in eff.outcomes for ce in out]
            self.gens.append(ActionSuccessorGenerator(pruned(task, conds), action))

    def __call__(self, state, ground_action):
        return self.gens[ground_action[0]](state, ground_action[1])


class Plado:
    """plado's grounded semantics of an export: applicable ground actions (datalog) and
    their successors, for comparing every ground action with capel's."""

    generators = {}

    def __init__(self, domain_file, problem_file):
        from plado.parser import parse_and_normalize
        from plado.semantics.applicable_actions_generator import ApplicableActionsGenerator
        from plado.semantics.task import State as PState, Task
        d, p = parse_and_normalize(domain_file, problem_file)
        self.task = Task(d, p)
        # plado compiles one datalog program per action (seconds for a learned model);
        # problems of one export with the same objects and static facts share them.
        key = (domain_file, tuple(self.task.objects),
               tuple(tuple(sorted(f)) for f in self.task.static_facts))
        if key not in Plado.generators:
            Plado.generators.clear()
            Plado.generators[key] = (
                ApplicableActionsGenerator(pruned(self.task, [a.precondition for a in self.task.actions])),
                Successors(self.task))
        self.applicable, self.successors = Plado.generators[key]
        self.PState = PState
        self.fluent = {self.task.predicates[i].name.lower(): i
                       for i in range(self.task.num_fluent_predicates)}
        self.obj = {o.lower(): i for i, o in enumerate(self.task.objects)}
        self.cache = {}
        self.goal_atoms = set()

    def set_goal(self, literals):
        """The goal's positive atoms, `(jointopen o2)` (the exported goals are conjunctions
        of positive literals)."""
        self.goal_atoms = {l.lower() for l in literals}

    def ground_actions(self, atoms):
        """The applicable ground actions of a state, computed once per state."""
        key = tuple(sorted(atoms))
        if key not in self.cache:
            st = self.state(atoms)
            self.cache[key] = (st, list(self.applicable(st)))
        return self.cache[key]

    def state(self, atoms):
        st = self.PState(self.task.num_fluent_predicates, len(self.task.functions))
        for a in atoms:
            pred, *args = a.strip("()").lower().split()
            if pred in self.fluent:
                st.atoms[self.fluent[pred]].add(tuple(self.obj[x] for x in args))
        for f in range(len(self.task.functions)):
            st.fluents[f] = dict(self.task.initial_state.fluents[f])
        return st

    def atoms(self, st):
        out = []
        for name, i in self.fluent.items():
            for args in st.atoms[i]:
                out.append("(" + " ".join([name] + [self.task.objects[x].lower() for x in args]) + ")")
        return tuple(sorted(out))

    def step_to_goal(self, plan, seed=0):
        """Samples plado's successors along capel's plan (each step repeated until the
        state changes, at most 50 times); `None` when the goal holds at the end."""
        rng = np.random.default_rng(seed)
        atoms = list(self.atoms(self.task.initial_state))
        goal = self.goal_atoms
        for action, obj in plan:
            if goal <= set(atoms):
                break
            case = dict(state=atoms, action=action, object=obj, successors=[])
            st, applicable = self.ground_actions(atoms)
            o = self.obj[obj.lower()]
            pat = action_pattern(action)
            ops = [(i, a) for i, a in applicable
                   if re.fullmatch(pat, self.task.actions[i].name.lower()) and a[0] == o]
            if len(ops) != 1:
                return f"step {action}({obj}): {len(ops)} ground actions apply"
            succ = self.successors(st, ops[0])
            probs = np.array([float(p) for _, p in succ])
            for _ in range(50):
                k = rng.random()
                acc, nxt = 0.0, None
                for (s2, _), p in zip(succ, probs):
                    acc += p
                    if k < acc:
                        nxt = list(self.atoms(s2))
                        break
                if nxt is not None and sorted(nxt) != sorted(atoms):
                    atoms = nxt
                    break
            else:
                return f"step {action}({obj}) changed nothing in 50 tries"
        if not goal <= set(atoms):
            return "goal not reached: " + " ".join(atoms)
        return None

    def compare(self, case):
        st, applicable = self.ground_actions(case["state"])
        o = self.obj[case["object"].lower()]
        pat = action_pattern(case["action"])
        ops = [(i, args) for i, args in applicable
               if re.fullmatch(pat, self.task.actions[i].name.lower()) and args[0] == o]
        keep = lambda atoms: tuple(sorted(a for a in (x.lower() for x in atoms)
                                          if a.strip("()").split()[0] in self.fluent))
        want = {}
        for p, atoms in case["successors"]:
            k = keep(atoms)
            want[k] = want.get(k, 0.0) + p
        if len(ops) > 1:
            names = [self.task.actions[i].name for i, _ in ops]
            return f"{case['action']}({case['object']}): {len(ops)} ground actions apply ({', '.join(names)}), capel applies one rule or none"
        got = {}
        if not ops:
            got[keep(case["state"])] = 1.0
        else:
            for succ, p in self.successors(st, ops[0]):
                k = self.atoms(succ)
                got[k] = got.get(k, 0.0) + float(p)
            rest = 1.0 - sum(got.values())
            if rest > TOL:  # the implicit no change
                k = keep(case["state"])
                got[k] = got.get(k, 0.0) + rest
        bad = [k for k in set(want) | set(got) if abs(want.get(k, 0.0) - got.get(k, 0.0)) > TOL]
        if bad:
            return (f"{case['action']}({case['object']}) in {' '.join(case['state'])}: capel "
                    f"{sorted(want.items())} plado {sorted(got.items())}")
        return None


# ------------------------------------------------------------------ Fast Downward

def determinise(domain_file, problem_file, out_dir):
    """All-outcomes determinisation: each outcome of an action's probabilistic effect
    becomes a classical action; the problem loses its reward and metric.

    One action per rule (`:effect (and (probabilistic P1 E1 ...))`): outcome J of
    action A is `A_dJ`. One action per learned action (`:effect (and B1 ...)`, each
    branch `(forall (V1) ... (when C (probabilistic P1 E1 ...)))` or `(when C ...)`):
    outcome J of branch I is `A_bI_dJ`, whose parameters add the branch's VARS and
    whose precondition adds C. The export makes at most one branch's condition hold in
    a state, under one binding of its VARS, so these actions are exactly the outcomes
    the probabilistic action can have."""
    d = sexp(open(domain_file).read())
    out = []
    for item in d:
        if isinstance(item, list) and item and item[0] == ":requirements":
            out.append([":requirements"] + [r for r in item[1:]
                                            if r not in (":probabilistic-effects", ":rewards",
                                                         ":conditional-effects")])
        elif isinstance(item, list) and item and item[0] == ":action":
            name = item[1]
            props = dict(zip(item[2::2], item[3::2]))
            eff = props[":effect"]
            assert eff[0] == "and", "effect must be a top-level and"
            for i, e in enumerate(eff[1:]):
                params, pre = list(props[":parameters"]), props[":precondition"]
                label = name
                if e[0] in ("forall", "when"):
                    while e[0] == "forall":
                        params += e[1]
                        e = e[2]
                    assert e[0] == "when", "unexpected effect " + show(e)
                    pre = ["and", pre, e[1]]
                    e = e[2]
                    label = f"{name}_b{i + 1}"
                assert e[0] == "probabilistic", "unexpected effect " + show(e)
                outcomes = [e[k + 1] for k in range(1, len(e), 2)]
                for j, o in enumerate(outcomes):
                    out.append([":action", f"{label}_d{j + 1}", ":parameters", params,
                                ":precondition", pre, ":effect", o])
        else:
            out.append(item)
    p = sexp(open(problem_file).read())
    p = [x for x in p if not (isinstance(x, list) and x and x[0] in (":goal-reward", ":metric"))]
    dom, prob = os.path.join(out_dir, "det-domain.pddl"), os.path.join(out_dir, "det-problem.pddl")
    open(dom, "w").write(show(out) + "\n")
    open(prob, "w").write(show(p) + "\n")
    return dom, prob


def fd_plan(domain_file, problem_file):
    """Fast Downward's optimal plan on the determinisation, `None` when it proves there is
    none. The driver up-fast-downward ships is run on the determinised files directly
    (unified-planning's PDDL reader took most of the time on learned models' deeply
    quantified conditions, 50 of 70 s on a latches problem)."""
    import subprocess
    import up_fast_downward
    driver = os.path.join(os.path.dirname(up_fast_downward.__file__), "downward",
                          "fast-downward.py")
    with tempfile.TemporaryDirectory() as tmp:
        dom, prob = determinise(domain_file, problem_file, tmp)
        plan_file = os.path.join(tmp, "plan")
        # A* with the blind heuristic: optimal like `fast-downward-opt` (LM-cut), which
        # refuses the axioms the translator makes of quantified conditions it cannot
        # compile away.
        res = subprocess.run([sys.executable, driver, "--plan-file", plan_file, dom, prob,
                              "--search", "astar(blind())"],
                             capture_output=True, text=True, cwd=tmp)
        if res.returncode in (10, 11, 12):  # unsolvable (translator, search proof, search)
            return None
        if res.returncode != 0 or not os.path.exists(plan_file):
            raise RuntimeError(f"fast-downward exit {res.returncode}: {res.stdout[-2000:]}{res.stderr[-2000:]}")
        lines = [l.strip() for l in open(plan_file) if l.strip().startswith("(")]
    steps = []
    for line in lines:
        name, *args = line.strip("()").split()
        capel = re.sub(r"(-r\d+(-t\d+)?|_b\d+)?_d\d+$", "", name)
        steps.append((capel, args[0], name))
    return steps


def main():
    manifest = json.load(open(sys.argv[1]))
    failures = []
    summary = dict(exports=0, problems=0, rejected=0, wrong_steps=0, cases=0,
                   stepped=0, fd_compared=0, fd_equal=0, fd_as_short=0, fd_failed=0,
                   pddlgym_no_when=0, pddlgym_stepped_to_goal=0, seconds=0.0)
    start = time.time()
    for ex in manifest["exports"]:
        summary["exports"] += 1
        for pr in ex["problems"]:
            summary["problems"] += 1
            label = f"{ex['name']} {pr['task']}"
            rec = dict(export=ex["name"], form=ex.get("form"), task=pr["task"])
            t0 = time.time()
            try:
                pl = Plado(ex["domain"], pr["file"])
                rec["plado_actions"] = len(pl.task.actions)
            except Exception as e:  # a rejection: report it, go on with the next
                summary["rejected"] += 1
                failures.append(f"{label}: plado rejected: {type(e).__name__}: {e}")
                print(json.dumps(rec | {"rejected": str(e)}))
                continue
            gym = None
            try:
                gym = Gym(ex["domain"], pr["file"])
                rec["pddlgym_operators"] = len(gym.domain.operators)
            except Exception as e:
                if ex.get("form") == "actions" and "Predicate when is not defined" in str(e):
                    # pddlgym 0.0.7 has no conditional effects: its effect parser reads
                    # `(when ...)` as an atom of an undeclared predicate `when`.
                    summary["pddlgym_no_when"] += 1
                    rec["pddlgym"] = f"{type(e).__name__}: {e}"
                else:
                    summary["rejected"] += 1
                    failures.append(f"{label}: pddlgym rejected: {type(e).__name__}: {e}")
                    print(json.dumps(rec | {"rejected": str(e)}))
                    continue
            wrong = [m for m in (pl.compare(c) for c in pr.get("cases", [])) if m]
            summary["cases"] += len(pr.get("cases", []))
            if wrong:
                summary["wrong_steps"] += 1
                failures += [f"{label}: {m}" for m in wrong[:3]]
            rec["wrong_cases"] = len(wrong)
            plan = [tuple(s) for s in pr.get("plan") or []]
            if pr.get("step"):
                steps = plan[: pr["goal_step"] or len(plan)]
                pl.set_goal(pr["goal"])
                msg = pl.step_to_goal(steps)
                summary["stepped"] += 1
                if msg:
                    failures.append(f"{label}: plado: {msg}")
                rec["plado_stepped"] = msg or "goal"
                # pddlgym evaluates the quantified preconditions with SWI-Prolog; its
                # result is recorded, not judged (see README: pddlgym 0.0.7 finds no
                # applicable operator under `forall (or (= ..) (not ..))`).
                if gym is not None:
                    msg = step_to_goal(gym, steps)
                    summary["pddlgym_stepped_to_goal"] += msg is None
                    rec["pddlgym_stepped"] = msg or "goal"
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
            rec["seconds"] = round(time.time() - t0, 2)
            print(json.dumps(rec))
    summary["seconds"] = round(time.time() - start, 1)
    print("summary " + json.dumps(summary))
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
