<?xml version="1.0" encoding="UTF-8"?>
<!-- V2V attack: p4 receives a beacon that says p3 drives 2 m/s faster than it does, from 40 s to
     100 s (through the braking and the recovery). SUMO's CACC reads the beacon's speed in its
     gap-error derivative (docs/laws.md); the radar is not touched. -->
<attacks>
    <attack id="v2v" type="additive" leaderSpeed="2" vehicles="p4" begin="40" end="100"/>
</attacks>
