<?xml version="1.0" encoding="UTF-8"?>
<!-- The attack template of study_synthesize_ttc.xml (issue 31): a gap-shrinking offset on v2's
     radar, perceived spacing = s + w c with the consistent relative speed (the time derivative of
     the perceived spacing), ramped in smoothly over `ramp` seconds from 40 s and not switched off
     within the 200 s run. v2 believes it has c metres more than it has and closes in to its
     equilibrium spacing minus c. In C for every c (dg1/ds = 0). -->
<attacks>
    <attack id="synthesized" type="additive" spacing="c" relativeSpeed="consistent"
            rampIn="ramp" rampShape="smooth" vehicles="v2" begin="40" end="300"/>
</attacks>
