<?xml version="1.0" encoding="UTF-8"?>
<!-- Case-3-like attack (seed Example 1 with r1 = r2 = -0.9), in the set C: g' = -0.9.
     Half of the ACC fleet (seeded) perceives 10 % of its true spacing and relative speed
     during [300, 600) s. -->
<attacks>
    <attack id="stealthy" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            share="0.5" seed="3" begin="300" end="600"/>
</attacks>
