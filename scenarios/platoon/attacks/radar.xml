<?xml version="1.0" encoding="UTF-8"?>
<!-- Radar attack: p4's radar spacing is shrunk by half (the seed's Case 3 form, g1 = -0.5 s,
     in set C) from 40 s to 100 s; the beacon is not touched. -->
<attacks>
    <attack id="radar" type="additive" spacing="-0.5*s" vehicles="p4" begin="40" end="100"/>
</attacks>
