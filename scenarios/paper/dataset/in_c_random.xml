<?xml version="1.0" encoding="UTF-8"?>
<!-- In the stealthy set C (g1' = g2' = -0.6 in [-1, 0], eq. 3.19), switched on and off at random
     (exponential periods, mean 15 s on, 25 s off) over [20, 200) s. -->
<attacks>
    <attack id="in_c_random" type="additive" spacing="-0.6*s" relativeSpeed="-0.6*dv"
            vehicles="v2" begin="20" end="200" meanOn="15" meanOff="25" seed="11"/>
</attacks>
