# Tests of validation/liggghts.
