# Tests of validation/analysis.
