<?xml version="1.0" encoding="UTF-8"?>
<!-- A detector constraint no attack can meet: the consistency detector's statistic below
     8 x (1 - 0.99) = 0.08 on training seeds 1 and 2, while the radar noise alone drives it to
     ~0.4 before any attack (experiment_detect.xml). -->
<study experiment="../../../scenarios/paper/experiment_detect.xml"
       attacks="../../../scenarios/paper/study_linear_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="2"/>
    <parameter name="r2" from="-1" to="0" count="2"/>
    <engine name="ode"/>
    <synthesize objective="asv" globalEvals="12" population="6" localEvals="6" confirm="none"
                checkSamples="101" checkProfileSamples="2">
        <trainingSeeds values="1 2"/>
        <heldOutSeeds values="3"/>
        <target id="impossible" evade="consistency" margin="0.99"/>
    </synthesize>
</study>
