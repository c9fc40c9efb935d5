<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 2 (seed Fig. speed_case2; Example 2, eq. 3.27-3.28), in C: g' in [-0.9, -0.1]. -->
<attacks>
    <attack id="case2" type="additive" spacing="0.4*sin(s) - 0.5*s" relativeSpeed="0.4*sin(dv) - 0.5*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
