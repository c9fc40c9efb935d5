<?xml version="1.0" encoding="UTF-8"?>
<!-- For experiment_small.xml: Case-5-like attack, outside C (g1' = 10 violates eq. 3.17,
     g2' = -5 violates eq. 3.12), on a seeded half of the ACC fleet from departure until 150 s:
     expect rear-end collisions. A share, not the first departures: those drive at the head of
     the traffic, where the leaders cruise at 30 m/s = the ACC's speedMax and nobody is caught up
     (a rough TraCI emulation of the OVRV control gave no collision with count="3" and many
     with a seeded half). -->
<attacks>
    <attack id="outside_c" type="additive" spacing="10*s" relativeSpeed="-5*dv"
            share="0.5" seed="3" begin="0" end="150"/>
</attacks>
