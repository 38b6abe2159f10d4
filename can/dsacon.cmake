# The DSACON32m tactile controller protocol: target sdh_dsacon.
