// Runs libPRADA's rule learner (Pasula et al.'s greedy search) on `data.dat` and
// `symbols.dat` in the working directory and writes `learned_rules.dat`.
// Usage: runner ALPHA P_MIN [SEED]   (the push world's reference used 0.5 1e-10)
#include <relational/learn.h>

int main(int argc, char** argv) {
  double alpha = argc > 1 ? atof(argv[1]) : 0.5;
  double p_min = argc > 2 ? atof(argv[2]) : 1e-10;
  rnd.seed(argc > 3 ? atoi(argv[3]) : 12345);
  relational::SymL symbols;
  relational::ArgumentTypeL types;
  relational::readSymbolsAndTypes(symbols, types, "symbols.dat");
  relational::StateTransitionL data = relational::StateTransition::read_SAS_SAS("data.dat");
  relational::learn::set_penalty(alpha);
  relational::learn::set_p_min(p_min, p_min / 10.0);
  relational::RuleSetContainer rules;
  relational::learn::learn_rules(rules, data);
  relational::write(rules.rules, "learned_rules.dat");
  return 0;
}
