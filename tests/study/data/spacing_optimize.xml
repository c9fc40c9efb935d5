<?xml version="1.0" encoding="UTF-8"?>
<!-- r1 over [-1.5, 0]: the constraint "attack in C" cuts the box at r1 = -1. -->
<study experiment="../../../scenarios/paper/experiment.xml" attacks="spacing_attacks.xml">
    <parameter name="r1" from="-1.5" to="0" count="7"/>
    <engine name="ode"/>
</study>
