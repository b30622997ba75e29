neckdyn_test(test_rigid LABEL unit LIBS neckdyn_rigid SOURCES unit/test_rigid.cpp)
neckdyn_test(test_rigid_groups LABEL unit LIBS neckdyn_model SOURCES unit/test_rigid_groups.cpp)
