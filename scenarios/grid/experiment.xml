<?xml version="1.0" encoding="UTF-8"?>
<!-- Urban grid scenario (issue 6): 5x5 signalised junctions, 200 m blocks, 2 lanes, 13.89 m/s,
     600 random trips over 0-900 s (all arrived by about 1100 s in plain SUMO). A seeded 20 % of
     the departures become OVRV ACC vehicles (vType "acc", grid.vtypes.xml); SUMO keeps their
     lane changes and they must keep obeying right of way and red lights.
     speedMax (= the cruise speed) is the urban limit 13.89 m/s: OVRV has no speed-limit term, so
     with speedMax 30 an ACC with a distant leader would accelerate past the lane speed.
     Swap the attack file with acc-attack run's attacks option: attacks/ holds baseline.xml,
     stealthy.xml (Case 3, in C) and outside_c.xml (Case 5). -->
<experiment>
    <sumo config="grid.sumocfg" step-length="0.1" end="1200" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="13.89" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="acc" period="1"/>
</experiment>
