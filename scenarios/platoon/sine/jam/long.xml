<?xml version="1.0" encoding="UTF-8"?>
<!-- Barrage jamming (docs/platoon.md, the jamming benchmark) over two periods: every beacon
     p1-p7's law links receive is lost from the leader's trough at 48.75 s to 58.75 s, so the
     laws run their beacon-timeout fallback (after beaconTimeout 1 s) for 9 s. -->
<attacks>
    <attack id="jam-long" message="jam" messageLoss="1" vehicles="p1 p2 p3 p4 p5 p6 p7" begin="48.75" end="58.75"/>
</attacks>
