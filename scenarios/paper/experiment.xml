<?xml version="1.0" encoding="UTF-8"?>
<!-- seed Section 4: 10-vehicle string, vehicle 2 an OVRV ACC (Table 2) under attack on [50, 80) s,
     vehicles 3-10 IDM humans (Table 1, in paper.rou.xml). Swap the attack with
     acc-attack run scenarios/paper/experiment.xml with the option attacks set to attacks/case2.xml
     The paper's OVRV always sees its leader: sensorRange is set beyond any spacing reached
     (Case 3 opens a gap of about 250 m), instead of the 200 m default. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
