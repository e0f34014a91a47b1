# verify: see include/twtlkit/verify/ (no sources yet)
twtlkit_module(verify
  SOURCES
    src/confidence.cpp
  DEPS twtlkit::mdp
  PRIVATE_DEPS CGAL::CGAL)
