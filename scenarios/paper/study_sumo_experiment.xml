<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's string with a seeded share of vehicles 2-10 driven by OVRV ACC (the study
     rewrites share= per run: ACC penetration) and an attack on a seeded share of that ACC
     fleet (the study rewrites the attack's share=: attacked share). Used by study_sumo.xml. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vType="acc" controller="ovrv"/>
    <acc share="0.3" seed="7" setType="acc" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="study_sumo_attacks.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <output trajectories="acc" period="1"/>
</experiment>
