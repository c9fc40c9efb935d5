<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 5 (seed Fig. speed_case5), outside C: g1' = 10 > 0 violates collision avoidance (eq. 3.17), g2' = -5 < -1 violates eq. 3.12. -->
<attacks>
    <attack id="case5" type="additive" spacing="10*s" relativeSpeed="-5*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
