<?xml version="1.0" encoding="UTF-8"?>
<!-- 64 runs on the ODE engine: long enough to interrupt an MPI sweep after a few have finished. -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="16"/>
    <parameter name="r2" values="-1 -0.5 -0.25 0"/>
    <engine name="ode" integrator="rk4" dt="0.01"/>
</study>
