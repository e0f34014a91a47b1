# automata: see include/twtlkit/automata/ (no sources yet)
twtlkit_module(automata DEPS twtlkit::logic)
