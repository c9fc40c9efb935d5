<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's experiment (experiment.xml) with SUMO 1.15's ACC law (Milanes & Shladover 2014,
     MSCFModel_ACC, SUMO's default gains; docs/laws.md) as vehicle 2's controller instead of OVRV.
     The actuator limits and the radar range are experiment.xml's, so only the law differs.
     acc-attack reproduce scenarios/paper runs it with every case (docs/laws.md, "Reproduce per law"). -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="acc" model="ACC" tau="1.0" minGap="2.5" length="5"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="acc"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
