<?xml version="1.0" encoding="UTF-8"?>
<!-- For experiment_small.xml: Case-5-like attack, outside C (g1' = 10 violates eq. 3.17,
     g2' = -5 violates eq. 3.12), on the first 3 ACC departures from their departure until
     150 s: expect rear-end collisions. -->
<attacks>
    <attack id="outside_c" type="additive" spacing="10*s" relativeSpeed="-5*dv"
            count="3" begin="0" end="150"/>
</attacks>
