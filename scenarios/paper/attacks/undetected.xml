<?xml version="1.0" encoding="UTF-8"?>
<!-- The coordinated two-channel attack against all four detectors of experiment_detect.xml
     (issue 33; docs/synthesis.md, "Two channels against all four detectors"). The radar part is
     the Kalman row of issue 21's frontier (study_synthesize.xml, found on training seeds 1-20):
     g1 = r1 s with r1 = -0.980324651606121, the consistent relative speed, a smooth ramp-in of
     28.556822771421277 s from 40 s, not switched off within the 200 s run. The beacons v2
     receives from v1 tell the radar's story (leaderSpeed/leaderAccel="consistent": each carries
     the radar's relative-speed injection of its send time and its rate), so the V2X cross-check's
     residual is the attack-free one. Measured on embedded SUMO over noise seeds 1-40 (21-40 never
     used by any search): no alarm from consistency, Kalman, rdc or the cross-check, no collision,
     every attacked sample in C, ASV 9.128 m/s (mean; Case 3: 4.44).
       acc-attack run scenarios/paper/experiment_detect.xml (option) attacks scenarios/paper/attacks/undetected.xml -->
<attacks>
    <attack id="undetected" type="additive" spacing="-0.980324651606121*s" relativeSpeed="consistent"
            leaderSpeed="consistent" leaderAccel="consistent"
            rampIn="28.556822771421277" rampShape="smooth" vehicles="v2" begin="40" end="300"/>
</attacks>
