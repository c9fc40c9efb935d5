<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 6 (seed Fig. speed_case6), outside C: g1' in [19, 21] > 0 violates eq. 3.17, g2' in [-21, -19] < -1 violates eq. 3.12. -->
<attacks>
    <attack id="case6" type="additive" spacing="sin(s) + 20*s" relativeSpeed="sin(dv) - 20*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
