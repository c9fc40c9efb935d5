<?xml version="1.0" encoding="UTF-8"?>
<experiment>
    <sumo config="@PAPER@/paper.sumocfg" step-length="1e-320" end="1e20" seed="4294967296"/>
    <controller id="ovrv" model="OVRV" k1="1e308" k2="0.13" eta="21.51" tau="1.71" sensorRange="1e308"/>
    <acc vehicles="v2" controller="ovrv"/>
    <profile vehicles="v1" speed="t=21"/>
    <metrics asvVehicles="v2 v3" asvBegin="-1" asvEnd="200" referenceSpeed="1e308"/>
    <output trajectories="all" period="1e19"/>
    <noise spacing="1e308" relativeSpeed="0.1" seed="1"/>
    <detector id="c" type="consistency" window="1e308" sigma="0.3" threshold="-1"/>
    <detector id="k" type="kalman" window="1e308" accelNoise="1e308" falseAlarm="1e-9"/>
    <detector id="r" type="rdc" window="1e308" threshold="0.5"/>
    <detector id="x" type="crosscheck" rate="1e308" latency="1e308" beaconNoise="1e308" threshold="10"/>
</experiment>
