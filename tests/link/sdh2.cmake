# Tests of the SDH2 codec.
