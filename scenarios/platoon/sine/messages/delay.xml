<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): every beacon p4 receives from p3 is held back
     0.5 s (below beaconTimeout 1 s: the law uses it, stale) from 50 s to 60 s. -->
<attacks>
    <attack id="delay" message="delay" messageDelay="0.5" vehicles="p4" begin="50" end="60"/>
</attacks>
