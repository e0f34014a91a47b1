# alloc: see include/twtlkit/alloc/ (no sources yet)
twtlkit_module(alloc DEPS twtlkit::verify)
