# logic: TWTL formulas — AST, parser, printer, time bounds, the semantics monitor, relaxations.
twtlkit_module(logic
  SOURCES
    src/diagnostic.cpp
    src/formula.cpp
)
