<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper experiment (experiment.xml) with surrogate safety measures (issue 31): min TTC
     (true and as v2 perceives it), TET, TIT and max DRAC of the ACC vehicle v2 in summary.json
     "safety", a ttc_s column in trajectories.csv and, on SUMO, SUMO's own SSM device on v2 (it
     also tracks v3 behind it) writing sumo/ssm.xml. Thresholds are SUMO's defaults; the range is
     raised from SUMO's 50 m to 100 m because the OVRV's equilibrium spacing at 21 m/s is
     eta + tau v = 57.4 m. docs/metrics.md#safety-measures.
       acc-attack run scenarios/paper/experiment_safety.xml (option) attacks scenarios/paper/attacks/case5.xml -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <safety ttc="3" drac="3" pet="2" range="100"/>
</experiment>
