# verify: see include/twtlkit/verify/ (no sources yet)
twtlkit_module(verify DEPS twtlkit::mdp)
