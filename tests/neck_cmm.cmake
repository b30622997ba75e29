# CMM muscle solids (src/neck/cmm_mesh.cpp, docs/model/cmm.md): mesher checks and the stretch run.
neckdyn_test(test_neck_cmm LABEL unit SOURCES unit/neck_cmm_mesh.cpp unit/neck_cmm_qlv.cpp)
target_include_directories(test_neck_cmm PRIVATE ${PROJECT_SOURCE_DIR}/src/neck)
neckdyn_test(test_neck_cmm_stretch LABEL verification SOURCES verification/neck_cmm_stretch.cpp)
target_include_directories(test_neck_cmm_stretch PRIVATE ${PROJECT_SOURCE_DIR}/src/neck)
