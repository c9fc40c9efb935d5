<?xml version="1.0" encoding="UTF-8"?>
<!-- Linear attacks on vehicle 2 over [50, 80) s (seed eq. 3.1): g1 = r1 s, g2 = r2 dv, with the
     study parameters r1, r2 (scenarios/paper/study_linear.xml). g1' = r1, g2' = r2, so the attack
     is in C (eq. 3.19) exactly when -1 <= r1, r2 <= 0; Remark 3.4 conjectures the maximal
     disruption on the boundary r1 = r2 = -1. -->
<attacks>
    <attack id="linear" type="additive" spacing="r1*s" relativeSpeed="r2*dv"
            vehicles="v2" begin="50" end="80"/>
</attacks>
