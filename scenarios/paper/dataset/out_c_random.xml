<?xml version="1.0" encoding="UTF-8"?>
<!-- Outside C: g1' = g2' = -1.5 < -1 violates rational driving (eq. 3.12); at random over [20, 200) s. -->
<attacks>
    <attack id="out_c_random" type="additive" spacing="-1.5*s" relativeSpeed="-1.5*dv"
            vehicles="v2" begin="20" end="200" meanOn="15" meanOff="25" seed="13"/>
</attacks>
