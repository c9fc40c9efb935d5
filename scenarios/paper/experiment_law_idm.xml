<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's experiment with the IDM (seed eq. 3.5) and the human drivers' Table 1 parameters as vehicle 2's
     automated controller. Same actuator limits and radar range as experiment.xml. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="idm" model="IDM" v0="30" T="1.5" s0="2" a="1.4" b="2" delta="4"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="idm"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
