# Learning primitives and simulator (TD(0), Q-learning, random streams).
twtlkit_test(learning_tests
  SOURCES
    learning_test.cpp
  DEPS twtlkit::mdp)
