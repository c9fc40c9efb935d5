<?xml version="1.0" encoding="UTF-8"?>
<!-- In C (seed Case 2's functions: g' in [-0.9, -0.1]), at random over [20, 200) s. -->
<attacks>
    <attack id="in_c_sine" type="additive" spacing="0.4*sin(s) - 0.5*s" relativeSpeed="0.4*sin(dv) - 0.5*dv"
            vehicles="v2" begin="20" end="200" meanOn="10" meanOff="30" seed="12"/>
</attacks>
