<?xml version="1.0" encoding="UTF-8"?>
<!-- A linear spacing attack g1 = r1 s (in C for -1 <= r1 <= 0, seed eq. 3.19) on a seeded
     share of the ACC fleet over [50, 80) s; study_sumo.xml sweeps r1 and the share. -->
<attacks>
    <attack id="fleet" type="additive" spacing="r1*s" relativeSpeed="r1*dv" share="0.5" seed="3"
            begin="50" end="80"/>
</attacks>
