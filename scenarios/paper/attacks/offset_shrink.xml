<?xml version="1.0" encoding="UTF-8"?>
<!-- A gap-shrinking radar offset (issue 31): the perceived spacing is s + 10 w(tau), w the smooth
     ramp 3x^2 - 2x^3 over 120 s from the onset at 20 s (full strength from 140 s), and the
     perceived relative speed is the time derivative of the perceived spacing
     (relativeSpeed="consistent"). v2 believes it is 10 m farther back than it is and settles
     10 m closer to v1: 47.2 m instead of the attack-free 57.4 m at 21 m/s (eta + tau v). The
     issue's spacing="-10" has the opposite sign: v2 believes it is closer and settles 10 m
     farther back (67.5 m, measured), which adds margin. Under experiment_detect.xml (noise seed 1)
     none of its four detectors alarms; under the leader's emergency brake of experiment_brake.xml
     v2 hits v1 where the attack-free string does not (docs/metrics.md#safety-under-an-emergency-brake).
       acc-attack run scenarios/paper/experiment_brake.xml (option) attacks scenarios/paper/attacks/offset_shrink.xml -->
<attacks>
    <attack id="offset_shrink" type="additive" spacing="10" relativeSpeed="consistent"
            rampIn="120" rampShape="smooth" vehicles="v2" begin="20" end="300"/>
</attacks>
