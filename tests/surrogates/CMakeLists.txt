# The surrogate maps (liqcrit::surrogates): spectra and row means kept, the FFT against a direct
# DFT, IAAFT's values and collapse flag, the mask policy, the row shifts' draw order, and the
# excess test's calibration on structureless fields and its power against an embedded band.
liqcrit_add_test(liqcrit_surrogates_tests SOURCES test_surrogates.cpp test_excess_test.cpp
                 LIBS liqcrit::surrogates liqcrit::core LABELS unit)
# The IAAFT null's size on 2000 fields: a long sweep, labelled `slow` (ctest -L slow).
liqcrit_add_test(liqcrit_surrogates_slow_tests SOURCES test_iaaft_size_slow.cpp
                 LIBS liqcrit::surrogates liqcrit::core LABELS slow)
