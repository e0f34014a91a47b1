# logic: TWTL formulas — AST, parser, printer, time bounds, the semantics monitor, relaxations.
twtlkit_module(logic
  SOURCES
    src/diagnostic.cpp
    src/formula.cpp
    src/monitor.cpp
    src/parse.cpp
    src/print.cpp
    src/trace.cpp
)
