<?xml version="1.0" encoding="UTF-8"?>
<!-- 4 x 3 linear attacks on the paper string, ODE engine: 12 runs. -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" values="-0.9 -0.6 -0.3 0"/>
    <parameter name="r2" from="-0.9" to="0" count="3"/>
    <engine name="ode"/>
</study>
