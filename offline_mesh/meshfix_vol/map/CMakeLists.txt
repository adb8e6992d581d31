# meshfix_vol_map: the locally injective volumetric map onto the input, the independent validator
# and the applications (meshfix-vol II). Owned by that issue.
