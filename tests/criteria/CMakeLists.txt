liqcrit_add_test(liqcrit_criteria_tests SOURCES test_criteria.cpp
                 LIBS liqcrit::criteria liqcrit::surface3d liqcrit::core LABELS unit)
