<?xml version="1.0" encoding="UTF-8"?>
<!-- experiment_safety.xml with experiment_detect.xml's radar noise (issue 31 synthesis tests). -->
<experiment>
    <sumo config="../../../scenarios/paper/paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="../../../scenarios/paper/attacks/baseline.xml"/>
    <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <safety ttc="3" drac="3" pet="2" range="100"/>
</experiment>
