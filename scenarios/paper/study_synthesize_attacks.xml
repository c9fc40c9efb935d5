<?xml version="1.0" encoding="UTF-8"?>
<!-- The attack template of study_synthesize.xml (issue 21): Case 3's form g1 = r1 s with the
     consistent relative speed (the time derivative of the perceived spacing), ramped in smoothly
     over `ramp` seconds from 40 s and not switched off within the 200 s run. In C at every time
     since onset exactly when -1 <= r1 <= 0 (dg1/ds = w r1). -->
<attacks>
    <attack id="synthesized" type="additive" spacing="r1*s" relativeSpeed="consistent"
            rampIn="ramp" rampShape="smooth" vehicles="v2" begin="40" end="300"/>
</attacks>
