loft_add_test(test_qp SOURCES qp_problem.cpp qp_backend.cpp active_set_qp.cpp admm_qp.cpp
              branch_and_bound.cpp)
