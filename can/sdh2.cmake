# The SDH2 joint controller protocol: target sdh_sdh2.
