<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 4 (seed Fig. speed_case4), outside C: g' = -2 < -1 violates rational driving (eq. 3.12). -->
<attacks>
    <attack id="case4" type="additive" spacing="-2*s" relativeSpeed="-2*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
