<?xml version="1.0" encoding="UTF-8"?>
<!-- For experiment_small.xml: Case-3-like attack (in C, g' = -0.9) on the first 3 ACC departures,
     active on [0, 150) s, i.e. from each target's departure: every departure happens before
     120 s and stays at least about 80 s (ramp vehicles) or 125 s (mainline), so exactly 3 vehicles
     are attacked whenever the run has 3 ACC vehicles (about 31 expected of 154 at share 0.2). -->
<attacks>
    <attack id="stealthy" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            count="3" begin="0" end="150"/>
</attacks>
