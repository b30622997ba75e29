neckdyn_test(test_elements LABEL unit LIBS neckdyn_elements SOURCES unit/test_solid_batch.cpp unit/test_qlv.cpp)
