<?xml version="1.0" encoding="UTF-8"?>
<!-- Case 3 made consistent and ramped in (issue 21; docs/synthesis.md): the perceived spacing is
     s + w(tau) g1(s) with g1 = -0.9 s (Case 3's), w a smooth ramp 3x^2 - 2x^3 over 20 s from the
     onset at 40 s (full strength from 60 s), and the perceived relative speed is the time
     derivative of the perceived spacing (relativeSpeed="consistent"). At every time since onset
     it is in C (dg1/ds = -0.9 w in [-1, 0]). It is not switched off within the 200 s run
     (end="300"): a switch-off 30 s after full strength, when the spacing has grown to ~300 m, makes
     the consistent relative speed carry 0.9 w'(tau) s, an apparent leader deceleration the Kalman
     detector sees (docs/synthesis.md).
       acc-attack run scenarios/paper/experiment_detect.xml (option) attacks scenarios/paper/attacks/case3_ramped.xml -->
<attacks>
    <attack id="case3_ramped" type="additive" spacing="-0.9*s" relativeSpeed="consistent"
            rampIn="20" rampShape="smooth" vehicles="v2" begin="40" end="300"/>
</attacks>
