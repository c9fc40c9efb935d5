<?xml version="1.0" encoding="UTF-8"?>
<!-- objective="ttc" on experiment.xml, which has no <safety>: refused before any run (issue 31). -->
<study experiment="../../../scenarios/paper/experiment.xml"
       attacks="../../../scenarios/paper/study_synthesize_ttc_attacks.xml">
    <parameter name="c" from="0" to="57" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="ttc" globalEvals="10" localEvals="0" confirm="none">
        <target id="none" evade=""/>
    </synthesize>
</study>
