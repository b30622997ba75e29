# Solver set-up and loop behaviour on small in-memory decks.
neckdyn_test(test_simulation LABEL unit SOURCES unit/test_simulation.cpp)
neckdyn_test(test_step_clock LABEL unit SOURCES unit/test_step_clock.cpp)
neckdyn_test(test_errors LABEL unit SOURCES unit/test_errors.cpp)
