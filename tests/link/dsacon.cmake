# Tests of the DSACON32m codec.
