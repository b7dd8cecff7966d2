"""Parses a PPDDL domain and problem with pddlgym's parser and prints what it read:
the number of operators, how many have probabilistic effects (with the probabilities
of their outcomes, the implicit no-change included), the objects and the goal."""
import sys
import warnings

warnings.filterwarnings("ignore")
from pddlgym.parser import PDDLDomainParser, PDDLProblemParser  # noqa: E402
from pddlgym.structs import ProbabilisticEffect  # noqa: E402

domain = PDDLDomainParser(sys.argv[1], expect_action_preds=False, operators_as_actions=True)
problem = PDDLProblemParser(sys.argv[2], domain.domain_name, domain.types, domain.predicates, domain.actions)
ops = list(domain.operators.values())
print("operators", len(ops))
print("probabilistic", sum(1 for op in ops if isinstance(op.effects, ProbabilisticEffect)))
for op in sorted(ops, key=lambda o: o.name):
    if isinstance(op.effects, ProbabilisticEffect):
        print("outcomes", op.name, " ".join(f"{p:.4f}" for p in op.effects.probabilities))
print("objects", len(problem.objects))
print("goal", str(problem.goal).lower())
