<?xml version="1.0" encoding="UTF-8"?>
<!-- g1 = r1 s only (g1' = r1): in C (seed eq. 3.19) exactly when -1 <= r1 <= 0. -->
<attacks>
    <attack id="spacing" type="additive" spacing="r1*s" vehicles="v2" begin="50" end="80"/>
</attacks>
