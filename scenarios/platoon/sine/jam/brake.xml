<?xml version="1.0" encoding="UTF-8"?>
<!-- Barrage jamming (docs/platoon.md, the jamming benchmark) during a braking phase: every beacon
     p1-p7's law links receive is lost from the leader's crest at 51.25 s (30.56 m/s) to its
     trough at 53.75 s (25.0 m/s): one half-period, the leader braking throughout. -->
<attacks>
    <attack id="jam-brake" message="jam" messageLoss="1" vehicles="p1 p2 p3 p4 p5 p6 p7" begin="51.25" end="53.75"/>
</attacks>
