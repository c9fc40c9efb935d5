<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper string with the leader's speed a study parameter vlead [m/s]: at vlead = 45 the
     leader reaches the end of the 8 km road before t = 200 s, so that run fails. -->
<experiment>
    <sumo config="../../../scenarios/paper/paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="vlead"/>
    <attacks file="../../../scenarios/paper/attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
