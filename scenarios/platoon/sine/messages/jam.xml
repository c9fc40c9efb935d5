<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): barrage jamming of p4's beacons from 50 s to
     60 s (CACC falls back to its ACC after beaconTimeout 1 s). -->
<attacks>
    <attack id="jam" message="jam" messageLoss="1" vehicles="p4" begin="50" end="60"/>
</attacks>
