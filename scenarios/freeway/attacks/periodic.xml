<?xml version="1.0" encoding="UTF-8"?>
<!-- Periodic window: Case-2-like attack (seed Example 2, in C: g' in [-0.9, -0.1]) on the first
     5 ACC departures, on for 30 s of every 60 s (duty 0.5) within [200, 800) s. -->
<attacks>
    <attack id="periodic" type="additive" spacing="0.4*sin(s) - 0.5*s" relativeSpeed="0.4*sin(dv) - 0.5*dv"
            count="5" begin="200" end="800" period="60" duty="0.5"/>
</attacks>
