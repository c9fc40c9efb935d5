<?xml version="1.0" encoding="UTF-8"?>
<!-- The feasible part of spacing_optimize.xml's range, to check that ASV is monotone in r1. -->
<study experiment="../../../scenarios/paper/experiment.xml" attacks="spacing_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="9"/>
    <engine name="ode"/>
</study>
