<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 1 (seed Fig. speed_case1), in the set C (eq. 3.19): g' in [-0.2, 0]. -->
<attacks>
    <attack id="case1" type="additive" spacing="0.1*sin(s) - 0.1*s" relativeSpeed="0.1*sin(dv) - 0.1*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
