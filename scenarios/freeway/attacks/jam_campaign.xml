<?xml version="1.0" encoding="UTF-8"?>
<!-- A jamming campaign at network scale (docs/platoon.md, "Freeway"): for experiment_cacc.xml (20 %
     of departures SUMO's CACC). A seeded half of the CACC fleet loses every beacon (barrage,
     messageLoss 1) from 300 s to 600 s: each falls back to its ACC (1.0 s gap) after
     beaconTimeout 1 s, and back to CACC when the window ends. On experiment.xml (OVRV, whose law
     reads no beacons) it changes nothing. -->
<attacks>
    <attack id="jam" message="jam" messageLoss="1" share="0.5" seed="3" begin="300" end="600"/>
</attacks>
