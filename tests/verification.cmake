# Whole-run verification against closed-form / analytical references (docs/testing.md).
neckdyn_test(test_verification LABEL verification SOURCES
  verification/test_uniaxial.cpp
  verification/test_prony.cpp
  verification/test_waves.cpp
  verification/test_patch.cpp
  verification/test_hourglass.cpp
  verification/test_cantilever.cpp
  verification/test_determinism.cpp
  verification/test_discrete_rigid.cpp
  verification/test_joint.cpp
  verification/test_end_plates.cpp
  verification/test_contact.cpp
  verification/test_preload.cpp)
