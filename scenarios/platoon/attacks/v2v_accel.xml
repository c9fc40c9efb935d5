<?xml version="1.0" encoding="UTF-8"?>
<!-- V2V attack on the beacon's acceleration: p4 receives a beacon whose acceleration is 1.5 m/s^2
     above p3's, from 40 s to 100 s. SUMO's CACC does not read it (no effect, docs/laws.md); the
     expression CACC of experiment_expression.xml closes in by ka 1.5 / ks = 6 m. -->
<attacks>
    <attack id="v2v_accel" type="additive" leaderAccel="1.5" vehicles="p4" begin="40" end="100"/>
</attacks>
