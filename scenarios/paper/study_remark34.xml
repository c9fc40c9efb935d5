<?xml version="1.0" encoding="UTF-8"?>
<!-- Remark 3.4 functionally (issue 21, docs/synthesis.md): the largest ASV over piecewise-linear
     g1, g2 in C with 8 segments each (study_remark34_attacks.xml: 16 slopes in [-1, 0]) on the
     paper string without noise or detectors (experiment.xml), searched on ODE euler, confirmed on
     embedded SUMO. Is the linear corner r1 = r2 = -1 (ASV 7.295) still the worst?
       acc-attack synthesize scenarios/paper/study_remark34.xml (option) out out/remark34 (option) jobs 2 -->
<study experiment="experiment.xml" attacks="study_remark34_attacks.xml">
    <parameter name="a1" from="-1" to="0" count="2"/>
    <parameter name="a2" from="-1" to="0" count="2"/>
    <parameter name="a3" from="-1" to="0" count="2"/>
    <parameter name="a4" from="-1" to="0" count="2"/>
    <parameter name="a5" from="-1" to="0" count="2"/>
    <parameter name="a6" from="-1" to="0" count="2"/>
    <parameter name="a7" from="-1" to="0" count="2"/>
    <parameter name="a8" from="-1" to="0" count="2"/>
    <parameter name="b1" from="-1" to="0" count="2"/>
    <parameter name="b2" from="-1" to="0" count="2"/>
    <parameter name="b3" from="-1" to="0" count="2"/>
    <parameter name="b4" from="-1" to="0" count="2"/>
    <parameter name="b5" from="-1" to="0" count="2"/>
    <parameter name="b6" from="-1" to="0" count="2"/>
    <parameter name="b7" from="-1" to="0" count="2"/>
    <parameter name="b8" from="-1" to="0" count="2"/>
    <engine name="ode"/>
    <synthesize objective="asv" global="GN_ISRES" globalEvals="1500" population="60" localEvals="600"
                starts="2" seed="1" confirm="sumo" checkSamples="501" checkProfileSamples="2">
        <target id="none" evade=""/>
    </synthesize>
</study>
