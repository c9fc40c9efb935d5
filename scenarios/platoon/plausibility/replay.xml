<?xml version="1.0" encoding="UTF-8"?>
<!-- Message attack replay (docs/detection.md, "Beacon plausibility"): every beacon p4 receives
     from 40 s to 100 s carries p3's payload (speed, acceleration, position) of 2 s earlier,
     with fresh stamps. -->
<attacks>
    <attack id="replay" message="replay" messageDelay="2" vehicles="p4" begin="40" end="100"/>
</attacks>
