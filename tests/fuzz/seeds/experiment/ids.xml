<?xml version="1.0" encoding="UTF-8"?>
<experiment>
    <sumo config="@PAPER@/paper.sumocfg" step-length="0.1" end="200" seed="7"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71" cruiseSpeed="25" cruiseGain="0.5"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000" supervisor="sumo"/>
    <controller id="idm" model="IDM" v0="30" T="1.5" s0="2" a="1" b="1.5" delta="4"/>
    <acc vehicles="v2 v4" controller="ovrv"/>
    <acc vehicles="v3" controller="idm"/>
    <profile vehicles="v1" speed="21 + 2*sin(0.1*t)"/>
    <attacks file="@PAPER@/attacks/case3.xml"/>
    <metrics asvVehicles="v2 v3 v4" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
    <output trajectories="attacked" period="0.5"/>
</experiment>
