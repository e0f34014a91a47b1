# automata: DFAs over 2^AP — the normal and the temporally relaxed DFA of a TWTL formula,
# completion, trimming, minimization, JSON/DOT export.
twtlkit_module(automata
  SOURCES
    src/dfa.cpp
  DEPS twtlkit::logic
)
