# Suites of meshfix-vol II (volumetric map, validator, applications).
