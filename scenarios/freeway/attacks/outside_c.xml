<?xml version="1.0" encoding="UTF-8"?>
<!-- Case-5-like attack, outside C: g1' = 10 > 0 violates collision avoidance (eq. 3.17),
     g2' = -5 < -1 violates eq. 3.12. The attacked ACC sees 11 times its true spacing and a
     closing leader as an opening one: expect rear-end collisions during [300, 600) s. -->
<attacks>
    <attack id="outside_c" type="additive" spacing="10*s" relativeSpeed="-5*dv"
            share="0.5" seed="3" begin="300" end="600"/>
</attacks>
