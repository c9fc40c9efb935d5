<?xml version="1.0" encoding="UTF-8"?>
<!-- For experiment_small.xml: Case-3-like attack (in C, g' = -0.9) on the first 3 ACC departures,
     active on [0, 150) s, i.e. from each target's departure (all 100 trips depart before 150 s),
     so exactly 3 vehicles are attacked whenever the run has 3 ACC vehicles (20 expected). -->
<attacks>
    <attack id="stealthy" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            count="3" begin="0" end="150"/>
</attacks>
