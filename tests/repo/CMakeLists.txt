# tests/repo: checks of the repository itself (it is whole on its own).
gyrorts_add_test(repo_tests LABEL unit
  SOURCES self_contained_test.cpp layering_test.cpp)
