# mdp: see include/twtlkit/mdp/ (no sources yet)
twtlkit_module(mdp DEPS twtlkit::automata)
