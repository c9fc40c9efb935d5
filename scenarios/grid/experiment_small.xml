<?xml version="1.0" encoding="UTF-8"?>
<!-- Small grid experiment for integration tests: grid_small.sumocfg (the 100 trips departing
     over 0-150 s), 200 s. A seeded 20 % of the departures become ACC; attacks/small_stealthy.xml
     attacks the first 3 ACC departures from their departure until 150 s. Swap it (acc-attack
     run's attacks option) with attacks/baseline.xml or attacks/small_outside_c.xml (Case 5,
     expect collisions, typically into vehicles queued at red lights). -->
<experiment>
    <sumo config="grid_small.sumocfg" step-length="0.1" end="200" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="13.89" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/small_stealthy.xml"/>
    <output trajectories="acc" period="1"/>
</experiment>
