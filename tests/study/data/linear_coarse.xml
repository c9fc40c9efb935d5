<?xml version="1.0" encoding="UTF-8"?>
<!-- A 5 x 5 grid over C of scenarios/paper/study_linear.xml (Remark 3.4 test). -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="5"/>
    <parameter name="r2" from="-1" to="0" count="5"/>
    <engine name="ode"/>
</study>
