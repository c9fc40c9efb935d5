<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 3 (seed Fig. speed_case3; Example 1 with r1 = r2 = -0.9), in C: g' = -0.9. -->
<attacks>
    <attack id="case3" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
