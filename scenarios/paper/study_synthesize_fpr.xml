<?xml version="1.0" encoding="UTF-8"?>
<!-- Damage against the false-alarm rate a detector's threshold buys (issue 21, docs/synthesis.md):
     study_synthesize.xml's template, seeds and budget, but each target's thresholds are the ones
     with the given false-alarm rate on the training seeds' attack-free runs (falseAlarmRate; the
     experiment's own thresholds raise none there), for consistency + Kalman and for the V2X
     cross-check. It exits 1: both cross-check targets are infeasible at this budget.
       acc-attack synthesize scenarios/paper/study_synthesize_fpr.xml (option) out out/synthesize_fpr (option) jobs 2 -->
<study experiment="experiment_detect.xml" attacks="study_synthesize_attacks.xml">
    <parameter name="r1" from="-1" to="0" count="2"/>
    <parameter name="ramp" from="1" to="40" count="2"/>
    <synthesize objective="asv" margin="0.1" global="GN_ISRES" globalEvals="60" population="12"
                localEvals="30" starts="1" seed="1" confirm="sumo">
        <trainingSeeds from="1" count="20"/>
        <heldOutSeeds from="21" count="20"/>
        <target id="ck_fpr0" evade="consistency kalman" falseAlarmRate="0"/>
        <target id="ck_fpr10" evade="consistency kalman" falseAlarmRate="0.1"/>
        <target id="ck_fpr25" evade="consistency kalman" falseAlarmRate="0.25"/>
        <target id="crosscheck_fpr10" evade="crosscheck" falseAlarmRate="0.1"/>
        <target id="crosscheck_fpr25" evade="crosscheck" falseAlarmRate="0.25" best="true"/>
    </synthesize>
</study>
