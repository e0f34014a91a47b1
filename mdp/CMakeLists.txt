# mdp: labeled MDPs (CSR), scenarios (YAML), the grid robot model, product MDPs, distance-to-F⊗, π^ε.
twtlkit_module(mdp
  SOURCES
    src/labeled_mdp.cpp
    src/learning.cpp src/simulator.cpp
  DEPS twtlkit::automata
  PRIVATE_DEPS yaml-cpp
)
