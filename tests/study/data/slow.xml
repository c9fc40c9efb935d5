<?xml version="1.0" encoding="UTF-8"?>
<!-- 60 runs, each on rk4 at dt = 0.005 s (40000 steps): long enough to kill the sweep midway. -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="20"/>
    <parameter name="r2" values="-1 -0.5 0"/>
    <engine name="ode" integrator="rk4" dt="0.005"/>
</study>
