<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's experiment with a user's own law written as an expression: the full velocity
     difference model (Jiang, Wu & Zhu 2001, Phys. Rev. E 64, 017101),
     a = kappa (V(s) - v) + lambda dv, with the optimal-velocity function
     V(s) = vmax/2 (tanh((s - sc)/w) + 1) scaled to this road (V(29.2 m) = 21 m/s).
     Its partials are numerical (docs/laws.md, "expression"). Same actuator limits and radar
     range as experiment.xml. -->
<experiment>
    <sumo config="paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="fvdm" model="expression"
                accel="kappa*(vmax/2*(tanh((s - sc)/w) + 1) - v) + lambda*dv"
                parameters="kappa=0.4 lambda=0.5 vmax=30 sc=25 w=10"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="1000"/>
    <acc vehicles="v2" controller="fvdm"/>
    <profile vehicles="v1" speed="21"/>
    <attacks file="attacks/baseline.xml"/>
    <metrics asvVehicles="v2 v3 v4 v5 v6 v7 v8 v9 v10" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>
