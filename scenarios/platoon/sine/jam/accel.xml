<?xml version="1.0" encoding="UTF-8"?>
<!-- Barrage jamming (docs/platoon.md, the jamming benchmark) during an acceleration phase: every
     beacon p1-p7's law links receive (the predecessor's and, for PATH and Flatbed, p0's) is lost
     from the leader's trough at 48.75 s (25.0 m/s) to its crest at 51.25 s (30.56 m/s): one
     half-period of the 0.2 Hz sinusoid, the leader accelerating throughout. -->
<attacks>
    <attack id="jam-accel" message="jam" messageLoss="1" vehicles="p1 p2 p3 p4 p5 p6 p7" begin="48.75" end="51.25"/>
</attacks>
