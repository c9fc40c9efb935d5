<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): from 50 s to 60 s a Sybil sender replaces p3
     in p4's beacons: it claims to be 10 m closer than p3 was at 49.9 s and to brake at 3 m/s^2
     (docs/experiments.md "Message attacks", ghost). -->
<attacks>
    <attack id="ghost" message="ghost" ghostGap="-10" ghostDecel="3" ghostMode="replace"
            vehicles="p4" begin="50" end="60"/>
</attacks>
